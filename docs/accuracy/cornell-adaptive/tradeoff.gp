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
set label 1 "* 0: adaptive-threshold=0 spp=4" at screen 0.68, screen 0.9300 font ',8'
set label 2 "* 1: adaptive-threshold=0 spp=16" at screen 0.68, screen 0.9090 font ',8'
set label 3 "* 2: adaptive-threshold=0 spp=64" at screen 0.68, screen 0.8880 font ',8'
set label 4 "* 3: adaptive-threshold=0.05 spp=4" at screen 0.68, screen 0.8670 font ',8'
set label 5 "  4: adaptive-threshold=0.05 spp=16" at screen 0.68, screen 0.8460 font ',8'
set label 6 "* 5: adaptive-threshold=0.05 spp=64" at screen 0.68, screen 0.8250 font ',8'
set label 7 "* 6: adaptive-threshold=0.2 spp=4" at screen 0.68, screen 0.8040 font ',8'
set label 8 "* 7: adaptive-threshold=0.2 spp=16" at screen 0.68, screen 0.7830 font ',8'
set label 9 "* 8: adaptive-threshold=0.2 spp=64" at screen 0.68, screen 0.7620 font ',8'
set label 42 "* on the Pareto front" at screen 0.68, screen 0.97 font ',8'
$points << EOD
0.114888 0.0361496 0
0.455379 0.0077635 1
1.77095 0.00160257 2
0.427068 0.00820371 3
1.79357 0.00166649 4
5.63908 0.000454905 5
0.288137 0.0104562 6
0.923848 0.00307293 7
2.26938 0.00131002 8
EOD
$front << EOD
0.114888 0.0361496
0.288137 0.0104562
0.427068 0.00820371
0.455379 0.0077635
0.923848 0.00307293
1.77095 0.00160257
2.26938 0.00131002
5.63908 0.000454905
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.7,0.5 left font ',9' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
