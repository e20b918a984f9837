# Drawn by `tessera tradeoff`; run `gnuplot tradeoff.gp` in this directory.
set terminal pngcairo size 960,680 noenhanced font 'sans,10'
set output 'tradeoff.png'
set logscale xy
set grid xtics ytics mxtics mytics
set xlabel 'CPU seconds (prepare + render)'
set ylabel 'relative MSE'
set title 'error against time: scenes/distributed-effects.txtpb'
set key top right
$points << EOD
0.049664 0.162808 "integrator=distributed spp=4 light-zones=1"
0.059002 0.165758 "integrator=distributed spp=4 light-zones=16"
0.197262 0.0419964 "integrator=distributed spp=16 light-zones=1"
0.242657 0.0417773 "integrator=distributed spp=16 light-zones=16"
0.803942 0.0251282 "integrator=distributed spp=64 light-zones=1"
1.06146 0.0253676 "integrator=distributed spp=64 light-zones=16"
3.65538 0.0207363 "integrator=distributed spp=256 light-zones=1"
3.85063 0.0207506 "integrator=distributed spp=256 light-zones=16"
0.089976 0.373034 "integrator=path spp=4 light-zones=1"
0.100679 0.377991 "integrator=path spp=4 light-zones=16"
0.326608 0.091576 "integrator=path spp=16 light-zones=1"
0.398989 0.0922313 "integrator=path spp=16 light-zones=16"
1.41804 0.0248605 "integrator=path spp=64 light-zones=1"
1.80007 0.0245784 "integrator=path spp=64 light-zones=16"
5.90405 0.00766552 "integrator=path spp=256 light-zones=1"
6.71249 0.00760514 "integrator=path spp=256 light-zones=16"
EOD
$front << EOD
0.049664 0.162808
0.197262 0.0419964
0.242657 0.0417773
0.803942 0.0251282
1.41804 0.0248605
1.80007 0.0245784
3.65538 0.0207363
5.90405 0.00766552
6.71249 0.00760514
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.8,0.6 left font ',8' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
