# Drawn by `tessera tradeoff`; run `gnuplot tradeoff.gp` in this directory.
set terminal pngcairo size 960,680 noenhanced font 'sans,10'
set output 'tradeoff.png'
set logscale xy
set grid xtics ytics mxtics mytics
set xlabel 'CPU seconds (prepare + render)'
set ylabel 'relative MSE'
set title 'error against time: scenes/cornell-box/cornell_box.txtpb'
set key top right
$points << EOD
0.21249 0.0374773 "adaptive-threshold=0 spp=4"
0.89586 0.00800326 "adaptive-threshold=0 spp=16"
3.3805 0.0020159 "adaptive-threshold=0 spp=64"
0.717348 0.00991418 "adaptive-threshold=0.05 spp=4"
2.81419 0.00210708 "adaptive-threshold=0.05 spp=16"
9.02778 0.000631847 "adaptive-threshold=0.05 spp=64"
0.458686 0.0119497 "adaptive-threshold=0.2 spp=4"
1.86908 0.00357325 "adaptive-threshold=0.2 spp=16"
4.05131 0.00168417 "adaptive-threshold=0.2 spp=64"
EOD
$front << EOD
0.21249 0.0374773
0.458686 0.0119497
0.717348 0.00991418
0.89586 0.00800326
1.86908 0.00357325
2.81419 0.00210708
3.3805 0.0020159
4.05131 0.00168417
9.02778 0.000631847
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.8,0.6 left font ',8' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
