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
set label 1 "* 0: quality=draft" at screen 0.68, screen 0.9300 font ',8'
set label 2 "* 1: quality=preview" at screen 0.68, screen 0.9090 font ',8'
set label 3 "* 2: quality=final" at screen 0.68, screen 0.8880 font ',8'
set label 42 "* on the Pareto front" at screen 0.68, screen 0.97 font ',8'
$points << EOD
0.074799 0.0410765 0
0.269047 0.0269868 1
1.45839 0.0212629 2
EOD
$front << EOD
0.074799 0.0410765
0.269047 0.0269868
1.45839 0.0212629
EOD
plot $points using 1:2 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'ladder point', \
     $points using 1:2:3 with labels offset char 0.7,0.5 left font ',9' notitle, \
     $front using 1:2 with linespoints lw 2 pt 6 ps 2 lc rgb '#d62728' title 'Pareto front'
