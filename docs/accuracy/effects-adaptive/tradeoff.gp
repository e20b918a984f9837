# Drawn by `tessera tradeoff`; run `gnuplot tradeoff.gp` in this directory.
set terminal pngcairo size 1200,680 noenhanced font 'sans,10'
set output 'tradeoff.png'
set logscale xy
set grid xtics ytics mxtics mytics
set xlabel 'CPU seconds (prepare + render)'
set ylabel 'relative MSE'
set title 'error against time: scenes/distributed-effects.txtpb'
set key top right
set rmargin at screen 0.66
set label 1 "* 0: adaptive-threshold=0 spp=4" at screen 0.68, screen 0.9300 font ',8'
set label 2 "  1: adaptive-threshold=0 spp=16" at screen 0.68, screen 0.9090 font ',8'
set label 3 "* 2: adaptive-threshold=0 spp=64" at screen 0.68, screen 0.8880 font ',8'
set label 4 "  3: adaptive-threshold=0.05 spp=4" at screen 0.68, screen 0.8670 font ',8'
set label 5 "* 4: adaptive-threshold=0.05 spp=16" at screen 0.68, screen 0.8460 font ',8'
set label 6 "* 5: adaptive-threshold=0.05 spp=64" at screen 0.68, screen 0.8250 font ',8'
set label 7 "* 6: adaptive-threshold=0.2 spp=4" at screen 0.68, screen 0.8040 font ',8'
set label 8 "* 7: adaptive-threshold=0.2 spp=16" at screen 0.68, screen 0.7830 font ',8'
set label 9 "* 8: adaptive-threshold=0.2 spp=64" at screen 0.68, screen 0.7620 font ',8'
set label 42 "* on the Pareto front" at screen 0.68, screen 0.97 font ',8'
$points << EOD
0.053927 0.124346 0
0.21791 0.0452913 1
0.802803 0.0252331 2
0.10134 0.0443972 3
0.392804 0.0255014 4
1.37078 0.0212629 5
0.084669 0.0434172 6
0.261608 0.0266798 7
0.947254 0.0227184 8
EOD
$front << EOD
0.053927 0.124346
0.084669 0.0434172
0.261608 0.0266798
0.392804 0.0255014
0.802803 0.0252331
0.947254 0.0227184
1.37078 0.0212629
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.7,0.5 left font ',9' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
