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
set label 1 "* 0: quality=draft integrator=path" at screen 0.68, screen 0.9300 font ',8'
set label 2 "* 1: quality=draft integrator=hybrid" at screen 0.68, screen 0.9090 font ',8'
set label 3 "* 2: quality=preview integrator=path" at screen 0.68, screen 0.8880 font ',8'
set label 4 "* 3: quality=preview integrator=hybrid" at screen 0.68, screen 0.8670 font ',8'
set label 5 "  4: quality=final integrator=path" at screen 0.68, screen 0.8460 font ',8'
set label 6 "* 5: quality=final integrator=hybrid" at screen 0.68, screen 0.8250 font ',8'
set label 42 "* on the Pareto front" at screen 0.68, screen 0.97 font ',8'
$points << EOD
0.210413 0.0110504 0
1.14012 0.00170869 1
1.01307 0.002826 2
2.70868 0.000291451 3
5.86076 0.000421867 4
8.31678 0.000144927 5
EOD
$front << EOD
0.210413 0.0110504
1.01307 0.002826
1.14012 0.00170869
2.70868 0.000291451
8.31678 0.000144927
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.7,0.5 left font ',9' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
