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
0.179933 0.0374773 "integrator=path spp=4"
0.734555 0.00800326 "integrator=path spp=16"
2.85447 0.0020159 "integrator=path spp=64"
11.4107 0.000515418 "integrator=path spp=256"
20.4929 0.000912685 "integrator=hybrid spp=4"
20.4716 0.000281868 "integrator=hybrid spp=16"
21.0747 0.00019499 "integrator=hybrid spp=64"
26.9628 0.00014188 "integrator=hybrid spp=256"
EOD
$front << EOD
0.179933 0.0374773
0.734555 0.00800326
2.85447 0.0020159
11.4107 0.000515418
20.4716 0.000281868
21.0747 0.00019499
26.9628 0.00014188
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.8,0.6 left font ',8' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
