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
set label 4 "  3: integrator=distributed spp=16 light-zones=16" at screen 0.68, screen 0.8670 font ',8'
set label 5 "* 4: integrator=distributed spp=64 light-zones=1" at screen 0.68, screen 0.8460 font ',8'
set label 6 "  5: integrator=distributed spp=64 light-zones=16" at screen 0.68, screen 0.8250 font ',8'
set label 7 "* 6: integrator=distributed spp=256 light-zones=1" at screen 0.68, screen 0.8040 font ',8'
set label 8 "  7: integrator=distributed spp=256 light-zones=16" at screen 0.68, screen 0.7830 font ',8'
set label 9 "  8: integrator=path spp=4 light-zones=1" at screen 0.68, screen 0.7620 font ',8'
set label 10 "  9: integrator=path spp=4 light-zones=16" at screen 0.68, screen 0.7410 font ',8'
set label 11 "  10: integrator=path spp=16 light-zones=1" at screen 0.68, screen 0.7200 font ',8'
set label 12 "  11: integrator=path spp=16 light-zones=16" at screen 0.68, screen 0.6990 font ',8'
set label 13 "* 12: integrator=path spp=64 light-zones=1" at screen 0.68, screen 0.6780 font ',8'
set label 14 "  13: integrator=path spp=64 light-zones=16" at screen 0.68, screen 0.6570 font ',8'
set label 15 "* 14: integrator=path spp=256 light-zones=1" at screen 0.68, screen 0.6360 font ',8'
set label 16 "  15: integrator=path spp=256 light-zones=16" at screen 0.68, screen 0.6150 font ',8'
set label 42 "* on the Pareto front" at screen 0.68, screen 0.97 font ',8'
$points << EOD
0.045411 0.124114 0
0.055313 0.124346 1
0.163557 0.0452028 2
0.204257 0.0452913 3
0.642337 0.0252151 4
0.806447 0.0252331 5
2.65083 0.0210686 6
3.71216 0.0210863 7
0.093252 0.384836 8
0.106497 0.378234 9
0.345648 0.0932793 10
0.396364 0.0929912 11
1.19971 0.0230602 12
1.57099 0.023083 13
4.86363 0.00694353 14
5.35293 0.00696795 15
EOD
$front << EOD
0.045411 0.124114
0.163557 0.0452028
0.642337 0.0252151
1.19971 0.0230602
2.65083 0.0210686
4.86363 0.00694353
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.7,0.5 left font ',9' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
