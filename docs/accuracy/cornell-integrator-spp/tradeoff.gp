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
set label 6 "  5: integrator=hybrid spp=16" at screen 0.68, screen 0.8250 font ',8'
set label 7 "* 6: integrator=hybrid spp=64" at screen 0.68, screen 0.8040 font ',8'
set label 8 "* 7: integrator=hybrid spp=256" at screen 0.68, screen 0.7830 font ',8'
set label 42 "* on the Pareto front" at screen 0.68, screen 0.97 font ',8'
$points << EOD
0.13184 0.0361496 0
0.476106 0.0077635 1
1.97275 0.00160257 2
7.94868 0.000358675 3
22.9749 0.000946243 4
25.0276 0.000523078 5
23.5029 0.000150465 6
27.3088 0.000116841 7
EOD
$front << EOD
0.13184 0.0361496
0.476106 0.0077635
1.97275 0.00160257
7.94868 0.000358675
23.5029 0.000150465
27.3088 0.000116841
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.7,0.5 left font ',9' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
