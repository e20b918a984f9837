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
1.72387 0.0158966 "max-depth=2"
2.28893 0.00514913 "max-depth=3"
2.95051 0.00182122 "max-depth=5"
3.24659 0.00187871 "max-depth=8"
3.61752 0.0020159 "max-depth=64"
EOD
$front << EOD
1.72387 0.0158966
2.28893 0.00514913
2.95051 0.00182122
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.8,0.6 left font ',8' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
