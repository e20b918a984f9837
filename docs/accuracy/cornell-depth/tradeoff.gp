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
set label 1 "* 0: max-depth=2" at screen 0.68, screen 0.9300 font ',8'
set label 2 "* 1: max-depth=3" at screen 0.68, screen 0.9090 font ',8'
set label 3 "* 2: max-depth=5" at screen 0.68, screen 0.8880 font ',8'
set label 4 "* 3: max-depth=8" at screen 0.68, screen 0.8670 font ',8'
set label 5 "  4: max-depth=64" at screen 0.68, screen 0.8460 font ',8'
set label 42 "* on the Pareto front" at screen 0.68, screen 0.97 font ',8'
$points << EOD
1.30201 0.0155143 0
1.79964 0.00478326 1
2.22634 0.00139631 2
1.81317 0.0014552 3
1.81722 0.00160257 4
EOD
$front << EOD
1.30201 0.0155143
1.79964 0.00478326
1.81317 0.0014552
2.22634 0.00139631
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.7,0.5 left font ',9' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
