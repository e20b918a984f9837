# Drawn by `tessera tradeoff`; run `gnuplot tradeoff.gp` in this directory.
set terminal pngcairo size 1200,680 noenhanced font 'sans,10'
set output 'tradeoff.png'
set logscale xy
set grid xtics ytics mxtics mytics
set xlabel 'CPU seconds (prepare + render)'
set ylabel 'relative MSE'
set title 'error against time: scenes/cornell-box/cornell_box.txtpb'
set key top right
set rmargin at screen 0.66
set label 1 "* 0: hemicube-resolution=16 spp=4" at screen 0.68, screen 0.9300 font ',8'
set label 2 "* 1: hemicube-resolution=16 spp=16" at screen 0.68, screen 0.9090 font ',8'
set label 3 "* 2: hemicube-resolution=16 spp=64" at screen 0.68, screen 0.8880 font ',8'
set label 4 "* 3: hemicube-resolution=32 spp=4" at screen 0.68, screen 0.8670 font ',8'
set label 5 "* 4: hemicube-resolution=32 spp=16" at screen 0.68, screen 0.8460 font ',8'
set label 6 "* 5: hemicube-resolution=32 spp=64" at screen 0.68, screen 0.8250 font ',8'
set label 42 "* on the Pareto front" at screen 0.68, screen 0.97 font ',8'
$points << EOD
1.18842 0.00209465 0
1.31399 0.00167008 1
1.81741 0.00130056 2
2.98174 0.00102254 3
3.08055 0.000598776 4
3.52975 0.000226409 5
EOD
$front << EOD
1.18842 0.00209465
1.31399 0.00167008
1.81741 0.00130056
2.98174 0.00102254
3.08055 0.000598776
3.52975 0.000226409
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.7,0.5 left font ',9' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
