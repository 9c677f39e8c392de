#!/usr/bin/env bash
# Run the benchmark scenes of prm/benchmarks/ with 1 and 2 threads and write
# doc/benchmarks.md.  Figures are measured on this machine, never copied.
#   scripts/run_benchmarks.sh [path/to/shatter] [source dir]
set -euo pipefail
exe="${1:-build/shatter}"
src="${2:-.}"
out="$src/doc/benchmarks.md"
work="$(mktemp -d)"
json() { # json FILE KEY: a top-level number of summary.json
  grep -o "\"$2\": -\?[0-9][0-9.eE+-]*" "$1" | head -1 | awk '{print $2}'
}
# json0 FILE KEY: as json, 0 when the key is absent: a scene without contact
# or particles has no such step component, and summary.json has none of its
# timing keys (contact_seconds, particle_seconds; session 16).
json0() {
  local v
  v=$(grep -o "\"$2\": -\?[0-9][0-9.eE+-]*" "$1" | head -1 | awk '{print $2}' || true)
  echo "${v:-0}"
}
# json_in FILE SECTION KEY: the number KEY of the object SECTION (summary.json
# has its keys in alphabetical order, one per line: "count" is both the
# fragments' and the particles').
json_in() {
  awk -v s="\"$2\":" -v k="\"$3\":" '$1 == s && NF == 1 {inside = 1; next}
    inside && $1 == k {v = $2; sub(",", "", v); print v; exit}
    inside && /^  [}]/ {inside = 0}' "$1" 2> /dev/null
}
{
  echo "# Benchmarks"
  echo
  echo "Measured by \`scripts/run_benchmarks.sh\` on $(date -u +%Y-%m-%d):"
  echo "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores,"
  echo "$(free -g | awk '/Mem:/{print $2}') GiB memory; build: Release, -O3 -march=native."
  echo
  echo "| scene | elements | particles | threads | steps | wall s | element-cycles/s | particle-steps/s | element pass s | node pass s | contact s | contact share | particle s | peak MB |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
} > "$out.tmp"
# A scene may name variants in lines "# benchmark variant: SUFFIX: ENTRY=VALUE"
# (run as NAME-SUFFIX with --set ENTRY=VALUE, besides the scene as it is).
for scene in "$src"/prm/benchmarks/*.prm; do
  base=$(basename "$scene" .prm)
  variants=("|")
  while IFS= read -r line; do
    variants+=("$line")
  done < <(sed -n 's/^# benchmark variant: \([^:]*\): \(.*\)$/\1|\2/p' "$scene")
  for variant in "${variants[@]}"; do
  suffix="${variant%%|*}"; entry="${variant#*|}"
  name="$base${suffix:+-$suffix}"
  extra=(); [ -n "$entry" ] && extra=(--set "$entry")
  for threads in 1 2; do
    dir="$work/$name-$threads"
    "$exe" "$scene" --quiet --overwrite --threads "$threads" \
      --set "Simulation/Output directory=$dir" "${extra[@]}"
    s="$dir/summary.json"
    wall=$(json "$s" wall_seconds)
    contact=$(json0 "$s" contact_seconds)
    steps=$(json "$s" steps)
    np=$(json_in "$s" particles count || true); np=${np:-0}
    # A body of particles has no element pass: no element-cycles then.
    epass=$(json "$s" element_pass_seconds)
    ecyc=$(awk -v e="$epass" -v c="$(json "$s" element_cycles_per_second)" 'BEGIN{print (e > 0.001 ? sprintf("%.3g", c) : "-")}')
    pcyc=$(awk -v n="$np" -v s="$steps" -v w="$wall" 'BEGIN{print (n > 0 ? sprintf("%.3g", n*s/w) : "-")}')
    printf "| %s | %s | %s | %s | %s | %.3f | %s | %s | %.3f | %.3f | %.3f | %.0f %% | %.3f | %.0f |\n" \
      "$name" "$(json "$s" cells)" "$np" "$threads" "$steps" \
      "$wall" "$ecyc" "$pcyc" "$epass" "$(json "$s" node_pass_seconds)" \
      "$contact" "$(awk -v c="$contact" -v w="$wall" 'BEGIN{print 100*c/w}')" \
      "$(json0 "$s" particle_seconds)" "$(json "$s" peak_memory_mb)" | tee -a "$out.tmp"
  done
  done
done
# The paper's scenes against its Table 1: simulation CPU time per frame and
# the renderer's seconds per frame (SHATTER_BENCH_RESOLUTION=preview for the
# small meshes; the paper's mesh sizes by default).  Skipped with SHATTER_BENCH_SCENES=0.
resolution="${SHATTER_BENCH_RESOLUTION:-paper}"
renderer="$(dirname "$exe")/shatter-render"
if [ "${SHATTER_BENCH_SCENES:-1}" != 0 ]; then
  {
    echo
    echo "## Scenes against the paper's Table 1 (resolution: $resolution, 2 threads)"
    echo
    echo "| scene | tets | nodes | particles at the end | frames | frame interval us | CPU s per frame | wall s per frame | elements / contact / particles / output s | render s per frame | reconstruction / clean-up / drawing s per frame | triangles per particle (after clean-up) |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
  } >> "$out.tmp"
  for name in vase_drop plate_drop; do
    dir="$work/scene-$name"
    "$exe" "$src/prm/$name.prm" --quiet --overwrite --threads 2 \
      --set "Scene/Resolution=$resolution" --set "Output/Write frames=false" \
      --set "Render/Render after run=false" --set "Simulation/Output directory=$dir"
    s="$dir/summary.json"
    rs="-"; tp="-"; rsplit="-"
    if [ -x "$renderer" ]; then
      "$renderer" "$dir" > /dev/null
      r="$dir/render/summary.json"
      rs=$(json "$r" seconds_per_frame)
      tp=$(printf "%.3g (%.3g)" "$(json "$r" triangles_per_particle)" \
        "$(json "$r" triangles_per_particle_after_cleanup)")
      rsplit=$(printf "%.3g / %.3g / %.3g" "$(json "$r" reconstruction_seconds_per_frame)" \
        "$(json "$r" cleanup_seconds_per_frame)" "$(json "$r" drawing_seconds_per_frame)")
    fi
    # Where the simulation's wall time goes (summary.json; output: the
    # timer section of frames and state files).
    split=$(printf "%.1f / %.1f / %.1f / %.1f" "$(json "$s" element_pass_seconds)" \
      "$(json0 "$s" contact_seconds)" "$(json0 "$s" particle_seconds)" "$(json "$s" output)")
    printf "| %s | %s | %s | %s | %s | %s | %.3g | %.3g | %s | %.3g | %s | %s |\n" "$name" \
      "$(json "$s" tets)" "$(json "$s" nodes)" "$(json "$s" particles)" \
      "$(json "$s" frames)" "$(json "$s" frame_interval_us)" \
      "$(json "$s" cpu_seconds_per_frame)" "$(json "$s" wall_seconds_per_frame)" \
      "$split" "$rs" "$rsplit" "$tp" | tee -a "$out.tmp"
  done
  {
    echo
    echo "The paper (a 2006 PC): vase 40.4K tets, 13.8K nodes, 3 445 particles, 650"
    echo "frames of 40 us, 37.2 CPU s per frame; plate 23.1K tets, 5.4K nodes, 644"
    echo "particles, 220 frames of 50 us, 21.5 s; rendering under 1 s per frame, about"
    echo "100 triangles per particle.  Targets: at most 2.5 CPU s per frame for"
    echo "vase_drop at paper resolution, rendering at most 0.5 s per frame."
  } >> "$out.tmp"
fi
{
  echo
  echo "Targets (issue tracker): elastic_block (hypoelastic Truesdell kernel with"
  echo "time-step control) at least 1.4e7 element-cycles/s on 1 thread and 2.5e7 on"
  echo "2 threads; full_kernel (Johnson-Cook + EOS + viscosity + damage + temperature)"
  echo "at least 1.5e7 on 2 threads with at least 100 000 tetrahedra; contact_cup"
  echo "(about 40 000 tetrahedra, every surface face a master segment): contact search"
  echo "and forces at most 25 % of the step time; particles (about 100 000 particles"
  echo "with about a dozen neighbours within the cutoff) at least 1.5e7 particle-steps/s"
  echo "on 2 threads (LAMMPS: 6.0e6 on one core, 1.48e7 on two MPI ranks)."
} >> "$out.tmp"
# The notes of earlier sessions (everything from the heading "## Notes" on)
# are kept.
if [ -f "$out" ] && grep -q '^## Notes' "$out"; then
  echo >> "$out.tmp"
  sed -n '/^## Notes/,$p' "$out" >> "$out.tmp"
fi
mv "$out.tmp" "$out"
rm -rf "$work"
echo "wrote $out"
