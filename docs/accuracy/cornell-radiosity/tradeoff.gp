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
2.62055 0.00132681 "hemicube-resolution=32 shooting-threshold=0.05"
2.98823 0.000351439 "hemicube-resolution=32 shooting-threshold=0.01"
3.39059 0.00033149 "hemicube-resolution=32 shooting-threshold=0.002"
7.7317 0.0013119 "hemicube-resolution=64 shooting-threshold=0.05"
8.20472 0.00029303 "hemicube-resolution=64 shooting-threshold=0.01"
8.6199 0.000265433 "hemicube-resolution=64 shooting-threshold=0.002"
20.1087 0.00129384 "hemicube-resolution=128 shooting-threshold=0.05"
20.9438 0.000281868 "hemicube-resolution=128 shooting-threshold=0.01"
21.1355 0.000252816 "hemicube-resolution=128 shooting-threshold=0.002"
EOD
$front << EOD
2.62055 0.00132681
2.98823 0.000351439
3.39059 0.00033149
8.20472 0.00029303
8.6199 0.000265433
21.1355 0.000252816
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.8,0.6 left font ',8' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
