# Drawn by `tessera tradeoff`; run `gnuplot tradeoff.gp` in this directory.
set terminal pngcairo size 960,680 noenhanced font 'sans,10'
set output 'tradeoff.png'
set logscale xy
set grid xtics ytics mxtics mytics
set xlabel 'CPU seconds (prepare + render)'
set ylabel 'relative MSE'
set title 'error against time: scenes/cornell-box/cornell_box.txtpb'
set key top right
$points << EOD
0.307484 0.0122504 "quality=draft integrator=path"
1.63342 0.00197944 "quality=draft integrator=hybrid"
1.57114 0.00333031 "quality=preview integrator=path"
3.77862 0.000311465 "quality=preview integrator=hybrid"
9.33239 0.000603141 "quality=final integrator=path"
9.70753 0.000135355 "quality=final integrator=hybrid"
EOD
$front << EOD
0.307484 0.0122504
1.57114 0.00333031
1.63342 0.00197944
3.77862 0.000311465
9.70753 0.000135355
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.8,0.6 left font ',8' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
