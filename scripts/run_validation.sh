#!/usr/bin/env bash
# The verification study: error against run time, observed orders of
# convergence, the scenes' energy and mass errors, and the matrix of stiff and
# extreme cases; writes doc/validation.md and its figures in doc/validation/.
# Figures are measured on this machine, never copied.
#   scripts/run_validation.sh [build dir] [source dir]
#   cmake --build build --target validation
# Environment: SHATTER_VALIDATION_QUICK=1 runs two resolutions per case, the
# scenes at preview only and the extreme cases with a short end time (a smoke
# test of the study itself, a few minutes); SHATTER_VALIDATION_PARTS
# (default "cases scenes extreme") selects the parts; SHATTER_VALIDATION_THREADS
# (default 1: wall times that other work on the machine disturbs least).
set -euo pipefail
build="$(cd "${1:-build}" && pwd)"
src="$(cd "${2:-.}" && pwd)"
exe="$build/shatter"
validate="$build/shatter-validate"
doc="$src/doc/validation.md"
figs="$src/doc/validation"
work="$build/validation"
quick="${SHATTER_VALIDATION_QUICK:-0}"
parts="${SHATTER_VALIDATION_PARTS:-cases scenes extreme}"
threads="${SHATTER_VALIDATION_THREADS:-1}"
mkdir -p "$work" "$figs"

# gnuplot (Debian's gnuplot-nox) for the figures.
if ! command -v gnuplot > /dev/null; then
  sudo=""
  [ "$(id -u)" != 0 ] && sudo="sudo"
  echo "run_validation: installing gnuplot-nox"
  $sudo apt-get install -y -qq gnuplot-nox > /dev/null || true
fi
have_gnuplot=0
command -v gnuplot > /dev/null && have_gnuplot=1

json() { # json FILE KEY: the first number after "KEY": in FILE
  grep -o "\"$2\": -\?[0-9][0-9.eE+-]*" "$1" 2> /dev/null | head -1 | awk '{print $2}'
}
# json_in FILE SECTION KEY: the number KEY of the object SECTION (summary.json
# has its keys in alphabetical order, one per line: "count" is both the
# fragments' and the particles').
json_in() {
  awk -v s="\"$2\":" -v k="\"$3\":" '$1 == s && NF == 1 {inside = 1; next}
    inside && $1 == k {v = $2; sub(",", "", v); print v; exit}
    inside && /^  [}]/ {inside = 0}' "$1" 2> /dev/null
}
# history FILE: "max|energy_error| last_energy_error min_dt last_time" from history.csv
history_figures() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
    { e = $col["energy_error"]; a = e < 0 ? -e : e; if (a > m) m = a;
      if ($col["dt"] > 0 && (d == "" || $col["dt"] < d)) d = $col["dt"];
      last = e; t = $col["time"] }
    END { printf "%.3g %.3g %.3g %.3g\n", m, last, d, t }' "$1"
}

# ---------------------------------------------------------------------------
# 1. The verification cases at several resolutions (shatter-validate).
if [[ " $parts " == *" cases "* ]]; then
  q=""
  [ "$quick" = 1 ] && q="--quick"
  "$validate" $q --threads "$threads" --output "$work/cases"
  if [ "$have_gnuplot" = 1 ]; then
    (cd "$figs" && gnuplot "$work/cases/plots.gp")
  fi
fi

# ---------------------------------------------------------------------------
# 2. The scenes: energy and mass errors, energy error against simulated time.
scene_rows="$work/scenes.md"
if [[ " $parts " == *" scenes "* ]]; then
  resolutions="preview paper"
  [ "$quick" = 1 ] && resolutions="preview"
  : > "$scene_rows"
  plot="$work/scenes.gp"
  {
    echo "set terminal pngcairo noenhanced size 1000,480 font 'DejaVu Sans,10'"
    echo "set output 'scenes_energy_error.png'"
    echo "set datafile separator ','"
    echo "set grid; set key outside right top"
    echo "set xlabel 'simulated time [ms]'; set ylabel 'relative energy error'"
    printf "plot "
  } > "$plot"
  first=1
  for name in vase_drop plate_drop; do
    for res in $resolutions; do
      dir="$work/scenes/$name-$res"
      start=$(date +%s.%N)
      "$exe" "$src/prm/$name.prm" --quiet --overwrite --threads "$threads" \
        --set "Scene/Resolution=$res" --set "Output/Write frames=false" \
        --set "Output/Write render states=false" \
        --set "Render/Render after run=false" \
        --set "Simulation/Output directory=$dir" || true
      wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN{printf "%.1f", b - a}')
      s="$dir/summary.json"
      read -r emax elast dtmin tend < <(history_figures "$dir/history.csv")
      m0=$(json "$s" initial); m1=$(json "$s" final)
      printf "| %s | %s | %s | %s | %s | %s | %s | %s | %.2g |\n" "$name" "$res" \
        "$(json "$s" cells)" "$(json_in "$s" particles count || echo 0)" "$wall" \
        "$(json "$s" relative_error)" "$(json "$s" max_relative_error)" "$dtmin" \
        "$(awk -v a="$m0" -v b="$m1" 'BEGIN{print (b - a) / a}')" >> "$scene_rows"
      [ $first = 1 ] || printf ", " >> "$plot"
      first=0
      printf "'%s' using (\$1*1e3):'energy_error' with lines lw 2 title '%s (%s)'" \
        "$dir/history.csv" "$name" "$res" >> "$plot"
    done
  done
  echo >> "$plot"
  if [ "$have_gnuplot" = 1 ]; then
    (cd "$figs" && gnuplot "$plot")
  fi
fi

# ---------------------------------------------------------------------------
# 3. The stiff and extreme cases: each runs to the end or stops at once with
# a diagnostic; a signal (crash), a time-out (hang) or a non-finite number in
# the outputs (garbage) is a failure of the method.
extreme_rows="$work/extreme.md"
if [[ " $parts " == *" extreme "* ]]; then
  # SHATTER_VALIDATION_EXTREME (a regular expression on the case titles)
  # runs some of the cases and appends their rows.
  filter="${SHATTER_VALIDATION_EXTREME:-}"
  [ -z "$filter" ] && : > "$extreme_rows"
  x="$src/prm/extreme"
  # name | scene | overrides (separated by ';')
  cases=(
    "near-incompressible, nu = 0.4999 (constant-strain)|$x/block_on_plane.prm|Material steel/Poisson's ratio=0.4999;Body block/Element formulation=constant-strain"
    "near-incompressible, nu = 0.4999 (nodal-pressure)|$x/block_on_plane.prm|Material steel/Poisson's ratio=0.4999;Body block/Element formulation=nodal-pressure"
    "very stiff, E x 1000|$x/block_on_plane.prm|Material steel/Young's modulus=210e12"
    "time-step safety factor 0.99|$x/block_on_plane.prm|Simulation/Time step safety factor=0.99"
    "time-step safety factor 1.2|$x/block_on_plane.prm|Simulation/Time step safety factor=1.2"
    "sliver elements (37 below 5 degrees)|$x/slivers.prm|"
    "badly graded mesh (0.15 to 4 mm)|$x/graded_mesh.prm|"
    "hypervelocity impact, 6.7 km/s (debris_cloud preview)|$src/prm/debris_cloud.prm|Output/Write render states=false;Render/Render after run=false"
    "copper on steel, 2 km/s|$x/copper_on_steel.prm|"
    "bodies that start interpenetrating|$x/interpenetrating.prm|"
    "inverted element at start|$x/inverted_element.prm|"
    "thin plate hit edge-on|$x/thin_plate_edge_on.prm|"
    "10^5 particles piled in a box|$x/particle_pile.prm|"
    "time-step safety factor 1.5 (beyond the stable step)|$x/block_on_plane.prm|Simulation/Time step safety factor=1.5"
    "time-step safety factor 2|$x/block_on_plane.prm|Simulation/Time step safety factor=2"
  )
  k=0
  for c in "${cases[@]}"; do
    IFS='|' read -r title scene overrides <<< "$c"
    k=$((k + 1))
    if [ -n "$filter" ] && ! [[ "$title" =~ $filter ]]; then continue; fi
    dir="$work/extreme/case_$k"
    rm -rf "$dir"
    mkdir -p "$work/extreme"
    args=(--quiet --overwrite --threads "$threads" --set "Simulation/Output directory=$dir")
    if [ -n "$overrides" ]; then
      IFS=';' read -ra sets <<< "$overrides"
      for s in "${sets[@]}"; do args+=(--set "$s"); done
    fi
    if [ "$quick" = 1 ]; then
      args+=(--set "Simulation/Maximum number of steps=300")
    fi
    start=$(date +%s.%N)
    set +e
    timeout 1200 "$exe" "$scene" "${args[@]}" > "$dir.log" 2>&1
    rc=$?
    set -e
    wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN{printf "%.1f", b - a}')
    emax="-"; elast="-"; dtmin="-"; tend="-"
    if [ -f "$dir/history.csv" ]; then
      read -r emax elast dtmin tend < <(history_figures "$dir/history.csv")
    fi
    garbage=0
    for f in "$dir/summary.json" "$dir/history.csv"; do
      [ -f "$f" ] && grep -qiE "nan|inf" "$f" && garbage=1
    done
    case $rc in
      0) outcome="ran to the end (t = $tend s)" ;;
      1) outcome="refused at input: $(grep -v '^$' "$dir.log" | tail -1 | cut -c1-220)" ;;
      3) outcome="stopped at t = $tend s: $(head -c 260 "$dir/diagnostic.txt" | tr '\n' ' ')" ;;
      124) outcome="**FAILED: hang (no end after 1200 s)**" ;;
      *) outcome="**FAILED: exit status $rc (crash)**" ;;
    esac
    [ $garbage = 1 ] && outcome="$outcome **FAILED: non-finite numbers written**"
    # Warnings of the run (input repaired, safety factor above 1).
    warning=$(awk '/^  "warnings":/ {w = 1; next} w && /^    "/ {sub(/^    "/, ""); print; exit} w && /^  [\]]/ {exit}' "$dir/summary.json" 2> /dev/null | sed 's/^[^:]*: //' | cut -c1-200 || true)
    [ -n "$warning" ] && outcome="$outcome; warning: $warning"
    outcome="${outcome//|//}"
    printf "| %s | %s | %s | %s | %s | %s |\n" "$title" "$outcome" "$elast" "$emax" \
      "$dtmin" "$wall" | tee -a "$extreme_rows"
  done
fi

# ---------------------------------------------------------------------------
# 4. doc/validation.md
{
  echo "# Validation: error against run time, stiff and extreme cases"
  echo
  echo "Written by \`scripts/run_validation.sh\` (\`cmake --build build --target"
  echo "validation\`) on $(date -u +%Y-%m-%d): $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs),"
  echo "$(nproc) cores, $(free -g | awk '/Mem:/{print $2}') GiB; Release build. Every figure below was"
  echo "measured by that command; nothing is copied by hand.$([ "$quick" = 1 ] && echo ' **Quick mode** (SHATTER_VALIDATION_QUICK=1): a smoke test, not the study.')"
  echo
  echo "## 1. Verification cases: error against run time and element size"
  echo
  echo "Each case (\`source/verification/cases.cc\`, the same code the test suite runs"
  echo "at size factor 1) is run at several element sizes h (of the mesh as it"
  echo "came out: h = (6 V / N)^(1/3), the edge of a cube of six mean elements) and, where the time"
  echo "step matters, two time-step safety factors.  The error is the relative"
  echo "deviation from the independent reference (analytic solution, Hugoniot,"
  echo "published simulation; see ../shared/reference/validation-cases.md and the"
  echo "comments of each case); for a bound (energy error, momentum) its value."
  echo "Wall time covers meshing and time steps on $threads thread(s)."
  echo
  if [ -f "$work/cases/verification.md" ]; then
    for f in "$figs"/*.png; do
      [ -f "$f" ] || continue
      b=$(basename "$f" .png)
      [ "$b" = scenes_energy_error ] && continue
      echo "![$b](validation/$b.png)"
      echo
    done
    # One table per case (shatter-validate writes them as one), then the
    # table of orders and the expected orders.
    awk -F'|' '
      /^\| case \| quantity \| safety \| h/ { header = $0; next }
      /^\|---/ && !orders { next }
      /^\| case \| quantity \| safety \| observed/ { orders = 1; print "### Observed orders of convergence\n"; print; next }
      orders || !/^\|/ { print; next }
      { c = $2; gsub(/ /, "", c);
        if (c != current) { current = c;
          print "\n### " c "\n"; print header; print "|---|---|---|---|---|---|---|---|---|---|---|" }
        print }' "$work/cases/verification.md"
  else
    echo "(not run)"
  fi
  echo
  echo "## 2. The scenes: energy and mass errors"
  echo
  echo "The paper's scenes at their resolutions (\`Scene/Resolution\`), frames off,"
  echo "$threads thread(s)."
  echo "Energy error: (E(t) - E(0) - W_ext) / scale at the end and its largest"
  echo "magnitude over the run (doc/user-guide.md); mass error: (m_end - m_0)/m_0"
  echo "with failed elements' mass on their nodes and particles."
  echo
  echo "| scene | resolution | tets | particles at the end | wall s | energy error at the end | max energy error | min dt [s] | mass error |"
  echo "|---|---|---|---|---|---|---|---|---|"
  [ -f "$scene_rows" ] && cat "$scene_rows"
  echo
  [ -f "$figs/scenes_energy_error.png" ] && echo "![energy error against simulated time](validation/scenes_energy_error.png)"
  echo
  echo "## 3. Stiff and extreme cases"
  echo
  echo "Each case must run to the end with no NaN and a bounded energy error, or"
  echo "stop at once with a diagnostic naming element, time and cause (exit status"
  echo "3, diagnostic.txt; bad input: exit status 1 with file, line and entry)."
  echo "A crash, a hang or non-finite numbers in the outputs would be marked"
  echo "FAILED.  The scenes are in \`prm/extreme/\` (overrides as in the script)."
  echo
  echo "| case | outcome | energy error at the end | max energy error | min dt [s] | wall s |"
  echo "|---|---|---|---|---|---|"
  [ -f "$extreme_rows" ] && cat "$extreme_rows"
  # The reading of these figures (hand-written, dated; doc/validation-notes.md).
  if [ -f "$src/doc/validation-notes.md" ]; then
    echo
    cat "$src/doc/validation-notes.md"
  fi
  # The brittle-fracture study (hand-written from the tests and scene runs
  # it names; doc/validation-brittle.md).
  if [ -f "$src/doc/validation-brittle.md" ]; then
    echo
    cat "$src/doc/validation-brittle.md"
  fi
} > "$doc.tmp"
mv "$doc.tmp" "$doc"
echo "wrote $doc"
