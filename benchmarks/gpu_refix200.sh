#!/usr/bin/env bash
# The 30 um results at 200 cells/d_p that predate the fix of the substrate's supports (ef5e3d6:
# at 30 um and 200 cells/d_p the fixed bottom sat one node plane below the substrate) and were
# not measured again (BENCHMARKS.md, "a defect in where the substrate's supports sit"), in one
# device call, the three jobs at once on the card:
#   1. the bare default (scenarios/ti64-900.toml) at 200 cells/d_p, whole run (H200 2026-12-17:
#      crater ratio 1.165, flattening 1.551, rebound 99.1 m/s);
#   2. the same with the 3.8 nm film (scenarios/ti64-900-oxide.toml; docs/film.md);
#   3. the jetting critical velocity at 200 cells/d_p (docs/vcrit.md: 450-600 m/s on 2026-12-17),
#      a bisection from that bracket to TOL_M_S (default 37.5 m/s).
# Here first: `python benchmarks/pack_warp_one.py`. Then carry [".gpu/one"] and
#   source benchmarks/gpu_setup_one.sh && bash benchmarks/gpu_refix200.sh
# Back in $OUT: gpu.txt, run_bare.txt, run_film.txt (the runs' summaries), vcrit_jetting.txt
# and vcrit.json, log.txt. No job starts past BUDGET_S (default 560 s); each is cut at it.
# A dry run on a CPU: DEVICE=cpu CELLS=6 OUT=/tmp/out bash benchmarks/gpu_refix200.sh
set -uo pipefail
export PYTHONPATH=/tmp/site:$PWD${PYTHONPATH:+:$PYTHONPATH} PYTHONUNBUFFERED=1
budget_s=${BUDGET_S:-560}
tol=${TOL_M_S:-37.5}
left() { local l=$(( budget_s - SECONDS )); echo $(( l > 1 ? l : 1 )); }
{ nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv 2>/dev/null || echo "no nvidia-smi"
  echo "commit: $(git rev-parse --short HEAD 2>/dev/null || echo unknown)"; } | tee "$OUT/gpu.txt"
rm -rf /tmp/refix200   # a warm machine keeps /tmp
ws=(python3 -m warp_spray.cli)
c200=(--set numerics.cells_per_diameter="${CELLS:-200}" --set output.rrd=false --device "${DEVICE:-cuda}" --quiet)
job() {  # job NAME COMMAND...: in the background, its output in $OUT/NAME.txt
  local name=$1; shift
  ( t=$SECONDS; timeout "$(left)" "$@" > "$OUT/$name.txt" 2>&1
    echo "$name: exit $?, $(( SECONDS - t )) s" >> "$OUT/log.txt" ) &
}
job run_bare "${ws[@]}" run scenarios/ti64-900.toml --out /tmp/refix200/bare --set output.snapshot_every=1000 "${c200[@]}"
job run_film "${ws[@]}" run scenarios/ti64-900-oxide.toml --out /tmp/refix200/film --set output.snapshot_every=1000 "${c200[@]}"
job vcrit_jetting "${ws[@]}" vcrit scenarios/ti64-900.toml --criterion jetting --low-m-s 450 --high-m-s 600 \
  --tolerance-m-s "$tol" --out /tmp/refix200/jetting "${c200[@]}"
wait
cp /tmp/refix200/jetting/vcrit.json "$OUT/" 2>/dev/null
cat "$OUT/log.txt"
grep -hE "crater ratio|flattening|rebound|film intact|metal contact|unaccounted|steps, " "$OUT"/run_*.txt
tail -5 "$OUT/vcrit_jetting.txt"
echo "done in $SECONDS s"
