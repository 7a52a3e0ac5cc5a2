#!/usr/bin/env bash
# Plots `surge sweep` results: ms per simulated second against the front's error against
# Martin & Moyce, Surge's runs beside LiquidFun's measured ones (tools/data), with each
# one's Pareto front (no other run of it is both faster and more accurate).
#   tools/scripts/plot_time_vs_error.sh SWEEP.csv PARTICLES OUT.png [LABEL]
# PARTICLES selects LiquidFun's rows (10082 or 100352); LABEL names Surge's runs in the key.
# Needs gnuplot (Debian: gnuplot-nox).
set -euo pipefail
if [ $# -lt 3 ] || [ $# -gt 4 ]; then echo "usage: $0 SWEEP.csv PARTICLES OUT.png [LABEL]" >&2; exit 2; fi
sweep=$1 particles=$2 out=$3 label=${4:-"Surge (every run of the sweep)"}
here="$(cd "$(dirname "$0")/../.." && pwd)"
command -v gnuplot >/dev/null || { echo "$0: gnuplot is missing (apt-get install gnuplot-nox)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# error, ms per simulated second, label.
awk -F, '!/^#/ && $1 != "N" { print $10, $9, $5 "x" $6 "t" ($7 ? "" : "s") }' "$sweep" > "$work/surge.dat"
awk -F, -v n="$particles" '!/^#/ && $1 == n { print $7, $6, $4 }' "$here/tools/data/liquidfun_time_vs_error.csv" \
  > "$work/liquidfun.dat"
pareto() { sort -g -k2 "$1" | awk 'BEGIN { best = 1e300 } $1 < best { best = $1; print }'; }
pareto "$work/surge.dat" > "$work/surge_front.dat"
pareto "$work/liquidfun.dat" > "$work/liquidfun_front.dat"
gnuplot <<GNUPLOT
set terminal png size 1000,700
set output "$out"
set title "Dam break, $particles particles: run time against error (front against Martin and Moyce, T in [0.41, 3.33])"
set xlabel "front RMS relative error against Martin and Moyce"
set ylabel "ms per simulated second"
set logscale y
set grid
set key top right
plot "$work/surge.dat" using 1:2 with points pt 7 ps 1 lc rgb "#3070d0" title "$label", \
     "$work/surge_front.dat" using 1:2 with linespoints lw 2 pt 7 lc rgb "#1040a0" title "Surge Pareto front", \
     "$work/liquidfun.dat" using 1:2 with points pt 5 ps 1 lc rgb "#d06030" title "LiquidFun 1.1 (one thread, measured)", \
     "$work/liquidfun_front.dat" using 1:2 with linespoints lw 2 pt 5 lc rgb "#a03010" title "LiquidFun Pareto front"
GNUPLOT
echo "wrote $out"
