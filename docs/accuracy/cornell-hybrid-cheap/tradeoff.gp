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
1.39491 0.00208791 "hemicube-resolution=16 spp=4"
1.55865 0.00144502 "hemicube-resolution=16 spp=16"
2.18783 0.00135715 "hemicube-resolution=16 spp=64"
3.16364 0.000983569 "hemicube-resolution=32 spp=4"
2.97172 0.000351439 "hemicube-resolution=32 spp=16"
3.56913 0.000265185 "hemicube-resolution=32 spp=64"
EOD
$front << EOD
1.39491 0.00208791
1.55865 0.00144502
2.18783 0.00135715
2.97172 0.000351439
3.56913 0.000265185
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.8,0.6 left font ',8' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
