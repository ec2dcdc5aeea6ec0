# gnuplot -e "dir='OUT'" [-e "label='...'"] examples/structure/comparison.gp  ->  OUT/comparison.png
# DEM, ZR and structured_zr through the reversal, against the strain after the switch.
if (!exists("dir")) dir = "."
if (!exists("label")) label = "held-out reversal"
set terminal pngcairo size 1400,900 font ",10"
set output dir."/comparison.png"
set termoption noenhanced
set datafile separator ","
set key autotitle columnhead
set multiplot layout 2,3 title label.", phi = 0.6, mu = 0.3, e = 0.8, gamma_dot = 0.1"
set xrange [-1:*]
set xlabel "strain after the reversal"
f = dir."/comparison.csv"
set ylabel "sigma_xy"
plot f u 2:3 w l lc rgb "gray" t "DEM", f u 2:8 w l lw 2 lc rgb "blue" t "ZR", f u 2:10 w l lw 2 lc rgb "red" t "structured_zr"
set ylabel "p"
plot f u 2:4 w l lc rgb "gray" t "DEM", f u 2:9 w l lw 2 lc rgb "blue" t "ZR", f u 2:11 w l lw 2 lc rgb "red" t "structured_zr"
set ylabel "Z"
plot f u 2:5 w l lc rgb "gray" t "DEM", f u 2:12 w l lw 2 lc rgb "red" t "structured_zr"
set ylabel "|dev A|"
plot f u 2:6 w l lc rgb "gray" t "DEM", f u 2:13 w l lw 2 lc rgb "red" t "structured_zr"
set ylabel "fabric angle [deg]"
plot f u 2:7 w p pt 7 ps 0.3 lc rgb "gray" t "DEM", f u 2:14 w l lw 2 lc rgb "red" t "structured_zr"
unset multiplot
