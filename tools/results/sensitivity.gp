# sensitivity.gp - how the loss-aware gain over the paper allocation moves
# when each machine parameter moves -30 % and +30 % (RUNS: the cycle they ran).
# gnuplot -e "data='sensitivity.csv'; out='sensitivity.png'; base=GAIN; runs='RUNS'" (written by page.sh)
set terminal pngcairo size 1000,560 noenhanced font "sans,11" linewidth 1.2
set output out
set datafile separator ","
set title sprintf("Loss-aware vs paper allocation, %s:\nthe gain with one parameter at -30 %% / +30 %% (as given: %+.1f %%)", runs, base)
set style data histograms
set style histogram clustered gap 1.5
set style fill solid 0.85 border -1
set boxwidth 0.9
set ylabel "energy gain of loss-aware over paper (%)"
set yrange [0:*]
set key top right
set grid ytics lc rgb "#dddddd"
set xtics rotate by -30
set arrow 1 from graph 0, first base to graph 1, first base nohead lc rgb "#555555" dt 2
plot data using "minus_gain_pct":xtic(1) title "parameter -30 %" lc rgb "#ff7f0e", \
     "" using "plus_gain_pct" title "parameter +30 %" lc rgb "#2ca02c"
