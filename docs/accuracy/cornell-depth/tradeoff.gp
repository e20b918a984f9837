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
1.78475 0.0158966 0
2.75789 0.00514913 1
3.03513 0.00182122 2
2.96417 0.00187871 3
3.00607 0.0020159 4
EOD
$front << EOD
1.78475 0.0158966
2.75789 0.00514913
2.96417 0.00187871
3.03513 0.00182122
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.7,0.5 left font ',9' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
