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
set label 1 "* 0: hemicube-resolution=32 shooting-threshold=0.05" at screen 0.68, screen 0.9300 font ',8'
set label 2 "* 1: hemicube-resolution=32 shooting-threshold=0.01" at screen 0.68, screen 0.9090 font ',8'
set label 3 "* 2: hemicube-resolution=32 shooting-threshold=0.002" at screen 0.68, screen 0.8880 font ',8'
set label 4 "  3: hemicube-resolution=64 shooting-threshold=0.05" at screen 0.68, screen 0.8670 font ',8'
set label 5 "* 4: hemicube-resolution=64 shooting-threshold=0.01" at screen 0.68, screen 0.8460 font ',8'
set label 6 "* 5: hemicube-resolution=64 shooting-threshold=0.002" at screen 0.68, screen 0.8250 font ',8'
set label 7 "  6: hemicube-resolution=128 shooting-threshold=0.05" at screen 0.68, screen 0.8040 font ',8'
set label 8 "  7: hemicube-resolution=128 shooting-threshold=0.01" at screen 0.68, screen 0.7830 font ',8'
set label 9 "* 8: hemicube-resolution=128 shooting-threshold=0.002" at screen 0.68, screen 0.7620 font ',8'
set label 42 "* on the Pareto front" at screen 0.68, screen 0.97 font ',8'
$points << EOD
2.99812 0.000896995 0
3.26601 0.000598776 1
3.64332 0.000595473 2
9.92989 0.000841373 3
8.67484 0.000533002 4
9.08573 0.000527276 5
21.5917 0.000834613 6
23.8882 0.000523078 7
23.1922 0.000515353 8
EOD
$front << EOD
2.99812 0.000896995
3.26601 0.000598776
3.64332 0.000595473
8.67484 0.000533002
9.08573 0.000527276
23.1922 0.000515353
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.7,0.5 left font ',9' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
