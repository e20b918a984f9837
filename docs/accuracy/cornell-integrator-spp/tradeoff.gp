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
set label 1 "* 0: integrator=path spp=4" at screen 0.68, screen 0.9300 font ',8'
set label 2 "* 1: integrator=path spp=16" at screen 0.68, screen 0.9090 font ',8'
set label 3 "* 2: integrator=path spp=64" at screen 0.68, screen 0.8880 font ',8'
set label 4 "* 3: integrator=path spp=256" at screen 0.68, screen 0.8670 font ',8'
set label 5 "  4: integrator=hybrid spp=4" at screen 0.68, screen 0.8460 font ',8'
set label 6 "* 5: integrator=hybrid spp=16" at screen 0.68, screen 0.8250 font ',8'
set label 7 "* 6: integrator=hybrid spp=64" at screen 0.68, screen 0.8040 font ',8'
set label 8 "* 7: integrator=hybrid spp=256" at screen 0.68, screen 0.7830 font ',8'
set label 42 "* on the Pareto front" at screen 0.68, screen 0.97 font ',8'
$points << EOD
0.179206 0.0374773 0
0.703013 0.00800326 1
3.06722 0.0020159 2
11.8634 0.000515418 3
19.6887 0.000912685 4
19.6075 0.000281868 5
20.4635 0.00019499 6
24.046 0.00014188 7
EOD
$front << EOD
0.179206 0.0374773
0.703013 0.00800326
3.06722 0.0020159
11.8634 0.000515418
19.6075 0.000281868
20.4635 0.00019499
24.046 0.00014188
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.7,0.5 left font ',9' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
