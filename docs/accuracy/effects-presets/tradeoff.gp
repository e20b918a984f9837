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
0.083054 0.0506493 "quality=draft"
0.299738 0.0266485 "quality=preview"
1.55826 0.0209393 "quality=final"
EOD
$front << EOD
0.083054 0.0506493
0.299738 0.0266485
1.55826 0.0209393
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.8,0.6 left font ',8' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
