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
set label 1 "* 0: integrator=distributed spp=4 light-zones=1" at screen 0.68, screen 0.9300 font ',8'
set label 2 "  1: integrator=distributed spp=4 light-zones=16" at screen 0.68, screen 0.9090 font ',8'
set label 3 "* 2: integrator=distributed spp=16 light-zones=1" at screen 0.68, screen 0.8880 font ',8'
set label 4 "* 3: integrator=distributed spp=16 light-zones=16" at screen 0.68, screen 0.8670 font ',8'
set label 5 "* 4: integrator=distributed spp=64 light-zones=1" at screen 0.68, screen 0.8460 font ',8'
set label 6 "  5: integrator=distributed spp=64 light-zones=16" at screen 0.68, screen 0.8250 font ',8'
set label 7 "* 6: integrator=distributed spp=256 light-zones=1" at screen 0.68, screen 0.8040 font ',8'
set label 8 "  7: integrator=distributed spp=256 light-zones=16" at screen 0.68, screen 0.7830 font ',8'
set label 9 "  8: integrator=path spp=4 light-zones=1" at screen 0.68, screen 0.7620 font ',8'
set label 10 "  9: integrator=path spp=4 light-zones=16" at screen 0.68, screen 0.7410 font ',8'
set label 11 "  10: integrator=path spp=16 light-zones=1" at screen 0.68, screen 0.7200 font ',8'
set label 12 "  11: integrator=path spp=16 light-zones=16" at screen 0.68, screen 0.6990 font ',8'
set label 13 "* 12: integrator=path spp=64 light-zones=1" at screen 0.68, screen 0.6780 font ',8'
set label 14 "* 13: integrator=path spp=64 light-zones=16" at screen 0.68, screen 0.6570 font ',8'
set label 15 "* 14: integrator=path spp=256 light-zones=1" at screen 0.68, screen 0.6360 font ',8'
set label 16 "* 15: integrator=path spp=256 light-zones=16" at screen 0.68, screen 0.6150 font ',8'
set label 42 "* on the Pareto front" at screen 0.68, screen 0.97 font ',8'
$points << EOD
0.0622 0.162808 0
0.071578 0.165758 1
0.201479 0.0419964 2
0.235495 0.0417773 3
0.837642 0.0251282 4
0.977101 0.0253676 5
3.08214 0.0207363 6
3.73423 0.0207506 7
0.084415 0.373034 8
0.106756 0.377991 9
0.36319 0.091576 10
0.404399 0.0922313 11
1.37864 0.0248605 12
1.55051 0.0245784 13
5.40729 0.00766552 14
5.9501 0.00760514 15
EOD
$front << EOD
0.0622 0.162808
0.201479 0.0419964
0.235495 0.0417773
0.837642 0.0251282
1.37864 0.0248605
1.55051 0.0245784
3.08214 0.0207363
5.40729 0.00766552
5.9501 0.00760514
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.7,0.5 left font ',9' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
