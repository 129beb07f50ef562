#!/usr/bin/env bash
# Which of Bay's two thresholds makes the bonded area grow with resolution? (film base case, 900 m/s)
cd /work/main; source /work/venv/bin/activate
for c in ${CELLS:-25 50}; do
  for v in "Yp0|--set adhesion.threshold_surface_exposure=0" "pE0|--set adhesion.extrusion_pressure_ratio=0" ${ONLY_TWO:+"x|"} \
           "both0|--set adhesion.threshold_surface_exposure=0 --set adhesion.extrusion_pressure_ratio=0"; do
    tag=${v%%|*}; x=${v#*|}
    warp-spray run scenarios/ti64-900-oxide-bond.toml --device cpu --set numerics.cells_per_diameter=$c --set output.rrd=false $x \
      --out /work/runs/ox-$c-$tag --quiet > /work/runs/ox-$c-$tag.txt 2>&1
    echo "$c $tag exit $? $(grep -E 'bonded fraction|bonded area' /work/runs/ox-$c-$tag.txt | tr -s ' ' | tr '\n' ';')"
  done
done
# then, for 100 cells/d_p, the same for pE0 and Yp0 (/work/runs/decomp100.sh)
