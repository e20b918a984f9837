# Farm utilisation over time from farm_sim's CSVs (see tests/bench/farm_sim.sh): the whole run,
# and the end of the last job, where the tail is.
# gnuplot -e "dir='docs/farm-sim'" tests/bench/farm_sim_plot.gp
set terminal pngcairo size 1100,520 font "sans,10"
set output dir.'/utilisation.png'
set multiplot layout 1,2 title "1,000 simulated workers on the real scheduler: workers rendering / workers alive"
set xlabel "simulated time (s)"
set yrange [0:1.05]
set grid
set key bottom left
set arrow 1 from 1119.5,0 to 1119.5,1.05 nohead dt 3 lw 2
set label 1 "ideal" at 1050,0.5
set title "whole run"
plot dir.'/no-backups.csv' using 1:2 with lines lw 2 title "no backup leases", \
     dir.'/backups-sqlite.csv' using 1:2 with lines lw 2 title "backup leases, SQLite store", \
     dir.'/backups-null.csv' using 1:2 with lines lw 1 dt 2 title "backup leases, no store"
unset arrow 1
unset label 1
set title "the tail"
set xrange [1140:1260]
set key top right
plot dir.'/no-backups.csv' using 1:2 with linespoints lw 2 pt 7 ps 0.5 title "no backup leases: ends 1254 s (1.120x ideal)", \
     dir.'/backups-sqlite.csv' using 1:2 with linespoints lw 2 pt 7 ps 0.5 title "backup leases: ends 1210 s (1.081x ideal)"
unset multiplot
