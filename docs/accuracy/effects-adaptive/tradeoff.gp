# Drawn by `tessera tradeoff`; run `gnuplot tradeoff.gp` in this directory.
set terminal pngcairo size 960,680 noenhanced font 'sans,10'
set output 'tradeoff.png'
set logscale xy
set grid xtics ytics mxtics mytics
set xlabel 'CPU seconds (prepare + render)'
set ylabel 'relative MSE'
set title 'error against time: scenes/distributed-effects.txtpb'
set key top right
$points << EOD
0.061924 0.165758 "adaptive-threshold=0 spp=4"
0.239633 0.0417773 "adaptive-threshold=0 spp=16"
0.957101 0.0253676 "adaptive-threshold=0 spp=64"
0.106981 0.0587762 "adaptive-threshold=0.05 spp=4"
0.463341 0.0256154 "adaptive-threshold=0.05 spp=16"
1.4527 0.0209393 "adaptive-threshold=0.05 spp=64"
0.08386 0.054705 "adaptive-threshold=0.2 spp=4"
0.294556 0.0264708 "adaptive-threshold=0.2 spp=16"
1.06986 0.0225391 "adaptive-threshold=0.2 spp=64"
EOD
$front << EOD
0.061924 0.165758
0.08386 0.054705
0.239633 0.0417773
0.294556 0.0264708
0.463341 0.0256154
0.957101 0.0253676
1.06986 0.0225391
1.4527 0.0209393
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.8,0.6 left font ',8' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
