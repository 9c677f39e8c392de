#!/usr/bin/env bash
# The cumulative fragment-mass distribution of one or more runs:
#   scripts/plot_fragment_masses.sh OUT.png LABEL OUTPUT_DIR [LABEL OUTPUT_DIR ...]
# reads OUTPUT_DIR/fragment_masses.csv (written at the end of a run in which
# elements can fail), draws N(>= m) against m / M (log-log, M the total mass)
# with gnuplot, and prints per run the least-squares exponent b of
# N(>= m) ~ m^-b over the mesh fragments (the masses the mesh resolves; the
# particles are single nodes and all about one node's mass).
set -euo pipefail
if [ $# -lt 3 ] || [ $(( ($# - 1) % 2 )) != 0 ]; then
  echo "usage: $0 OUT.png LABEL OUTPUT_DIR [LABEL OUTPUT_DIR ...]" >&2
  exit 2
fi
command -v gnuplot > /dev/null || { echo "$0: needs gnuplot (apt-get install gnuplot-nox)" >&2; exit 1; }
out="$1"
shift
plots=""
while [ $# -gt 0 ]; do
  label="$1"
  csv="$2/fragment_masses.csv"
  shift 2
  [ -f "$csv" ] || { echo "$0: no $csv" >&2; exit 1; }
  # Least squares of log N against log m over the distinct masses of the
  # mesh fragments (the count of the last of equal masses).
  fit=$(awk -F, 'NR > 1 && $5 == "mesh" && $2 > 0 {
                   if ($2 != last) { x = log($3); y = log($4); n++; sx += x; sy += y; sxx += x * x; sxy += x * y }
                   last = $2 }
                 END { if (n >= 3 && n * sxx - sx * sx > 0)
                         printf "%.3f %d", -(n * sxy - sx * sy) / (n * sxx - sx * sx), n;
                       else printf "nan %d", n }' "$csv")
  b=${fit% *}
  n=${fit#* }
  echo "$label: exponent b = $b of N(>= m) ~ m^-b over $n mesh fragments"
  [ -n "$plots" ] && plots="$plots, "
  plots="$plots'$csv' using 3:4 with steps lw 2 title '$label (mesh fragments: b = $b)'"
done
gnuplot <<EOF
set terminal pngcairo noenhanced size 900,600 font 'DejaVu Sans,11'
set output '$out'
set datafile separator ','
set logscale xy
set format x '%.0e'
set format y '%g'
set xlabel 'fragment mass / total mass  m / M'
set ylabel 'number of fragments of at least m   N(>= m)'
set key top right
set grid
plot $plots
EOF
echo "wrote $out"
