#!/usr/bin/env bash
# Adhesion's critical velocities on one GPU (issue 18), in one device call. Here, first:
#   python benchmarks/pack_warp_one.py
# then one call with carry [".gpu/one"] and the command
#   source benchmarks/gpu_setup_one.sh && PLAN=base bash benchmarks/gpu_adhesion.sh
# PLAN picks the set of searches (each `warp-spray vcrit --criterion adhesion` on CUDA, many at
# once on the one GPU, each under the remaining BUDGET_S, default 560 s):
#   base:        Ti-6Al-4V bare at 25, 50, 100 cells/d_p; CP-Ti bare, both with the 3.8 nm film,
#                both at 573 K, at 50 cells/d_p; 20 um OFHC-Cu and Al-1100 at 50 cells/d_p;
#                Ti-6Al-4V bare at 200 cells/d_p as a scan
#                of fixed velocities (a bisection there does not fit one call)
#   converge:    Ti-6Al-4V and CP-Ti bare at 50 and 100 cells/d_p
#   sensitivity: Ti-6Al-4V bare at 50 cells/d_p with each adhesion parameter halved and doubled,
#                and the film thickness 1, 2, 5, 7 nm
#   bound:       the formation-limited bound (adhesion.separation_law=unbreakable, docs/bonding.md)
#                with resolution: searches for Ti-6Al-4V bare at 50 and 100 cells/d_p, with the
#                3.8 nm film and CP-Ti bare at 100; Ti-6Al-4V bare at 200 cells/d_p as a scan of
#                fixed velocities around the 100 cells/d_p bracket (640-700 m/s on the CPU after
#                the bond points' fix of 2026-12-18); and the bilinear base cases (900 m/s, bare
#                and with the film) at 200 cells/d_p, for the bonded area's convergence
#   fixed200:    every 200 cells/d_p probe of bound and bound200 again after the supports' fix of
#                ef5e3d6 (the fixed bottom one node plane low at 30 um, 200 cells/d_p)
#   bound300:    the bound's probes for Ti-6Al-4V bare at 300 cells/d_p, 400-650 m/s
# Back in $OUT: gpu.txt, adhesion.log, one folder per search with its vcrit.json (probes'
# result.h5 files stay on the machine), summary.md (python -m benchmarks.adhesion_table), and
# probes.md: every search's and scan's probes with their bonded area, adhesion work per bonded
# area and books (python -m benchmarks.adhesion_table --probes).
set -uo pipefail
export PYTHONPATH=/tmp/site:$PWD${PYTHONPATH:+:$PYTHONPATH} PYTHONUNBUFFERED=1
budget_s=${BUDGET_S:-560}
plan=${PLAN:-base}
work=/tmp/adhesion
mkdir -p "$work" "$OUT/searches"
log="$OUT/adhesion.log"
left() { local l=$(( budget_s - SECONDS )); echo $(( l > 1 ? l : 1 )); }
{ nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv 2>/dev/null || echo "no nvidia-smi"; } | tee "$OUT/gpu.txt"
ws=(python3 -m warp_spray.cli)
common=(--set output.rrd=false --set output.interval_ns=1 --device cuda --quiet)
# 0. compile every kernel once (a small impact with film and adhesion), before the parallel jobs
t0=$SECONDS
timeout "$(left)" "${ws[@]}" run scenarios/ti64-900-oxide-bond.toml --set numerics.cells_per_diameter=12 \
  --set adhesion.max_time_ns=60 --out "$work/warmup" --force "${common[@]}" >> "$log" 2>&1
echo "warm-up (compile): rc $?, $(( SECONDS - t0 )) s" | tee -a "$log"
search() {  # search NAME SCENARIO LOW HIGH TOL [--set ...]: one vcrit search in the background
  local name=$1 scn=$2 lo=$3 hi=$4 tol=$5; shift 5
  ( t=$SECONDS; timeout "$(left)" "${ws[@]}" vcrit "$scn" --criterion adhesion --low-m-s "$lo" --high-m-s "$hi" \
      --tolerance-m-s "$tol" --out "$work/$name" "${common[@]}" "$@" > "$work/$name.txt" 2>&1
    rc=$?; mkdir -p "$OUT/searches/$name"; cp "$work/$name.txt" "$OUT/searches/$name/" 2>/dev/null
    cp "$work/$name/vcrit.json" "$OUT/searches/$name/" 2>/dev/null
    for d in "$work/$name"/v-*; do [ -f "$d/result.h5" ] && python3 -m benchmarks.adhesion_table --probe "$d" \
      >> "$OUT/searches/$name/probes.txt" 2>&1; done
    echo "$name: rc $rc, $(( SECONDS - t )) s" >> "$log" ) &
}
probe() {  # probe NAME SCENARIO V [--set ...]: one run at a fixed velocity in the background
  local name=$1 scn=$2 v=$3; shift 3   # NAME may be SCAN/v-V: a scan folder read like a search's
  mkdir -p "$(dirname "$work/$name")" "$(dirname "$OUT/searches/scan/$name")"
  ( t=$SECONDS; timeout "$(left)" "${ws[@]}" run "$scn" --set projectile.velocity_m_s="$v" --out "$work/$name" --force \
      "${common[@]}" "$@" > "$work/$name.txt" 2>&1
    rc=$?; python3 -m benchmarks.adhesion_table --probe "$work/$name" \
      >> "$OUT/searches/scan/$name.txt" 2>&1
    echo "$name: rc $rc, $(( SECONDS - t )) s" >> "$log" ) &
}
B=scenarios/ti64-900-bond.toml; C=scenarios/cp-ti-900-bond.toml
BF=scenarios/ti64-900-oxide-bond.toml; CF=scenarios/cp-ti-900-oxide-bond.toml
c50=(--set numerics.cells_per_diameter=50)
if [ "$plan" = base ]; then
  search ti64-25 $B 600 2000 50 --set numerics.cells_per_diameter=25
  search ti64-50 $B 600 2000 50 "${c50[@]}"
  search ti64-100 $B 600 2000 50 --set numerics.cells_per_diameter=100
  search cpti-50 $C 400 2000 50 "${c50[@]}"
  search ti64-film-50 $BF 600 2000 50 "${c50[@]}"
  search cpti-film-50 $CF 400 2000 50 "${c50[@]}"
  search ti64-573K-50 $B 600 2000 50 "${c50[@]}" --set projectile.temperature_K=573
  search cpti-573K-50 $C 400 2000 50 "${c50[@]}" --set projectile.temperature_K=573
  search cu-50 scenarios/cu-600.toml 200 1500 50 --set adhesion.enabled=true
  search al-50 scenarios/al-600.toml 200 1500 50 --set adhesion.enabled=true
  for v in 900 1300 1700; do probe ti64-200-v$v $B $v --set numerics.cells_per_diameter=200; done
elif [ "$plan" = converge ]; then   # the critical velocity with resolution, now that jet droplets are ejecta
  search ti64-50 $B 600 2000 50 "${c50[@]}"
  search ti64-100 $B 600 2000 50 --set numerics.cells_per_diameter=100
  search cpti-50 $C 400 2000 50 "${c50[@]}"
  search cpti-100 $C 400 2000 50 --set numerics.cells_per_diameter=100
elif [ "$plan" = sensitivity ]; then
  for k in threshold_surface_exposure:0.4 extrusion_pressure_ratio:1.1547 strength_factor:1 critical_opening_nm:100; do
    key=${k%%:*}; val=${k##*:}
    search "half-$key" $B 600 2000 50 "${c50[@]}" --set "adhesion.$key=$(python3 -c "print($val/2)")"
    search "double-$key" $B 600 2000 50 "${c50[@]}" --set "adhesion.$key=$(python3 -c "print(min($val*2, 0.95) if '$key'=='threshold_surface_exposure' else $val*2)")"
  done
  for t in 1 2 5 7; do
    search "film-${t}nm" $BF 600 2000 50 "${c50[@]}" --set film.particle_thickness_nm=$t --set film.substrate_thickness_nm=$t
  done
elif [ "$plan" = bound ]; then
  U=(--set adhesion.separation_law=unbreakable)
  c100=(--set numerics.cells_per_diameter=100)
  for v in 640 670 700 730; do
    probe ti64-200-scan/v-$v $B $v "${U[@]}" --set numerics.cells_per_diameter=200
  done
  probe ti64-bilinear-200/v-900 $B 900 --set numerics.cells_per_diameter=200
  probe ti64-film-bilinear-200/v-900 $BF 900 --set numerics.cells_per_diameter=200
  search ti64-100 $B 500 1000 10 "${U[@]}" "${c100[@]}"
  search ti64-film-100 $BF 500 1000 20 "${U[@]}" "${c100[@]}"
  search cpti-100 $C 600 1200 25 "${U[@]}" "${c100[@]}"
  search ti64-50 $B 500 900 10 "${U[@]}" "${c50[@]}"
elif [ "$plan" = bound200 ]; then   # after PLAN=bound (2026-12-21): 200 cells/d_p held Ti-6Al-4V at 640-730 m/s
  U=(--set adhesion.separation_law=unbreakable)
  for v in 500 560 600 625; do probe ti64-200-scan2/v-$v $B $v "${U[@]}" --set numerics.cells_per_diameter=200; done
  for v in 620 670 710 740; do probe cpti-200-scan/v-$v $C $v "${U[@]}" --set numerics.cells_per_diameter=200; done
  # the outcome near the 50 cells/d_p bound is not monotone in v (700 adhered, 718.75 undecided, 734.38 adhered)
  for v in 705 712.5 725 729; do probe ti64-50-band/v-$v $B $v "${U[@]}" "${c50[@]}"; done
elif [ "$plan" = fixed200 ]; then   # every 200 cells/d_p probe again after the supports' fix (ef5e3d6):
  U=(--set adhesion.separation_law=unbreakable)   # at 30 um and 200 cells/d_p the bottom sat one plane low
  c200=(--set numerics.cells_per_diameter=200)
  for v in 450 500 530 560 600 625 670 730; do probe ti64-200-fixed/v-$v $B $v "${U[@]}" "${c200[@]}"; done
  for v in 500 550 590 620 670 740; do probe cpti-200-fixed/v-$v $C $v "${U[@]}" "${c200[@]}"; done
  probe ti64-bilinear-200-fixed/v-900 $B 900 "${c200[@]}"
  probe ti64-film-bilinear-200-fixed/v-900 $BF 900 "${c200[@]}"
elif [ "$plan" = bound300 ]; then   # does the bound's fall go on past 200 cells/d_p (h = 0.1 um, below
  U=(--set adhesion.separation_law=unbreakable)   # Ti-6Al-4V's 0.17 um thermal length over 10 ns)?
  for v in 400 450 500 550 600 650; do
    probe ti64-300/v-$v $B $v "${U[@]}" --set numerics.cells_per_diameter=300
  done
fi
wait
python3 -m benchmarks.adhesion_table "$OUT/searches" > "$OUT/summary.md" 2>> "$log"
for d in "$work"/*/; do   # every folder with probes (searches and scans): one table each
  compgen -G "$d/v-*" > /dev/null && { echo "== $(basename "$d")"; python3 -m benchmarks.adhesion_table --probes "$d"; }
done > "$OUT/probes.md" 2>> "$log"
echo "done in $SECONDS s" | tee -a "$log"
