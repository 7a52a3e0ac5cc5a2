#!/usr/bin/env bash
# Plots `surge sweep` results: ms per simulated second against the front's error against
# Martin & Moyce, Surge's runs beside LiquidFun's measured ones (tools/data), with each
# one's Pareto front (no other run of it is both faster and more accurate). When the sweep
# has rest-tank figures (its rest_compression and E_rest columns are filled), a second plot
# OUT_rest.png shows ms per simulated second against E_rest = |rest compression - 1|, with
# Surge's Pareto front and LiquidFun's measured compression at its default settings. Runs of
# the accurate-water preset (model column accurateWater) get their own series and front.
#   tools/scripts/plot_time_vs_error.sh SWEEP.csv PARTICLES OUT.png [LABEL]
# PARTICLES selects LiquidFun's rows (10082 or 100352); LABEL names Surge's runs in the key.
# Needs gnuplot (Debian: gnuplot-nox).
set -euo pipefail
if [ $# -lt 3 ] || [ $# -gt 4 ]; then echo "usage: $0 SWEEP.csv PARTICLES OUT.png [LABEL]" >&2; exit 2; fi
sweep=$1 particles=$2 out=$3 label=${4:-"Surge (every run of the sweep)"}
rest_out="${out%.png}_rest.png"
here="$(cd "$(dirname "$0")/../.." && pwd)"
liquidfun="$here/tools/data/liquidfun_time_vs_error.csv"
command -v gnuplot >/dev/null || { echo "$0: gnuplot is missing (apt-get install gnuplot-nox)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Columns by header name, so older sweeps (without the rest or model columns) still plot.
# error, ms per simulated second, label; LiquidFun's model (or no model column) to NAME.dat,
# the accurate-water preset to NAME_accurate.dat.
split_models() {  # ERROR_COLUMN NAME
  awk -F, -v e="$1" -v out="$work/$2" '/^#/ { next } !header { for (k = 1; k <= NF; ++k) col[$k] = k; header = 1; next }
    (e in col) && $col[e] != "" {
      file = ("model" in col && $col["model"] == "accurateWater") ? out "_accurate.dat" : out ".dat"
      print $col[e], $col["ms_per_sim_second"], $col["substep"] "x" $col["threads"] "t" ($col["simd"] ? "" : "s") > file }' \
    "$sweep"
  touch "$work/$2.dat" "$work/$2_accurate.dat"
}
split_models E_MM surge
split_models E_rest surge_rest
awk -F, -v n="$particles" '!/^#/ && $1 == n { print $7, $6, $4 }' "$liquidfun" > "$work/liquidfun.dat"
pareto() { sort -g -k2 "$1" | awk 'BEGIN { best = 1e300 } $1 < best { best = $1; print }'; }
pareto "$work/surge.dat" > "$work/surge_front.dat"
pareto "$work/surge_accurate.dat" > "$work/surge_accurate_front.dat"
pareto "$work/liquidfun.dat" > "$work/liquidfun_front.dat"
# The preset's series, when the sweep ran it.
accurate_plot() {  # NAME
  [ -s "$work/$1_accurate.dat" ] || return 0
  echo ", \"$work/$1_accurate.dat\" using 1:2 with points pt 9 ps 1 lc rgb \"#20a050\" title \"Surge, accurate-water preset\", \
     \"$work/$1_accurate_front.dat\" using 1:2 with linespoints lw 2 pt 9 lc rgb \"#108030\" title \"preset Pareto front\""
}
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
     "$work/liquidfun_front.dat" using 1:2 with linespoints lw 2 pt 5 lc rgb "#a03010" title "LiquidFun Pareto front" $(accurate_plot surge)
GNUPLOT
echo "wrote $out"

if [ ! -s "$work/surge_rest.dat" ] && [ ! -s "$work/surge_rest_accurate.dat" ]; then
  echo "$sweep has no rest figures (an older sweep, or --no-rest): no $rest_out"
  exit 0
fi
pareto "$work/surge_rest.dat" > "$work/surge_rest_front.dat"
pareto "$work/surge_rest_accurate.dat" > "$work/surge_rest_accurate_front.dat"
# LiquidFun's compression at rest (bench/README.md, "LiquidFun's figures"), measured once at its
# defaults (dt 1/60, 3 iterations): the bodies scene's layer (30,380 particles) settled 10 s,
# surface 2.98 against a lattice height of 4.65; and 0.74 at 10k, t = 30 s (the baseline of
# its staticPressure comparison; the scene is not named there). Both
# placed at the time LiquidFun takes for PARTICLES at dt 1/60 x 3 on the dam break.
lf_time=$(awk -F, -v n="$particles" '!/^#/ && $1 == n && $2 == "1/60" && $3 == 3 { print $6 }' "$liquidfun")
lf_plot=""
if [ -n "$lf_time" ]; then
  awk -v t="$lf_time" 'BEGIN { c = 2.98 / 4.65; print (c < 1 ? 1 - c : c - 1), t }' > "$work/liquidfun_rest.dat"
  awk -v t="$lf_time" 'BEGIN { print 1 - 0.74, t }' > "$work/liquidfun_rest_10k.dat"
  lf_plot=", \"$work/liquidfun_rest.dat\" using 1:2 with points pt 5 ps 2 lc rgb \"#d06030\" title \"LiquidFun 1.1 at 1/60 x 3: 0.64 (30,380-particle layer, 10 s)\", \
     \"$work/liquidfun_rest_10k.dat\" using 1:2 with points pt 4 ps 2 lw 2 lc rgb \"#d06030\" title \"LiquidFun 1.1 at 1/60 x 3: 0.74 (10k, t = 30 s)\""
fi
settle=$(awk '/^#/ && match($0, /settled [0-9.]+ s/) { print substr($0, RSTART + 8, RLENGTH - 10); exit }' "$sweep")
gnuplot <<GNUPLOT
set terminal png size 1000,700
set output "$rest_out"
set termoption noenhanced
set title "Water at rest: the $particles-particle dam break's water as a layer [0, 4w] x [0, w/2], settled ${settle:-?} s"
set xlabel "E_rest = |surface / lattice packing height - 1|  (surface: 99th percentile of y)"
set ylabel "ms per simulated second (dam break, same dt and iterations)"
set logscale y
set grid
set key top right
plot "$work/surge_rest.dat" using 1:2 with points pt 7 ps 1 lc rgb "#3070d0" title "$label", \
     "$work/surge_rest_front.dat" using 1:2 with linespoints lw 2 pt 7 lc rgb "#1040a0" title "Surge Pareto front" $lf_plot $(accurate_plot surge_rest)
GNUPLOT
echo "wrote $rest_out"
