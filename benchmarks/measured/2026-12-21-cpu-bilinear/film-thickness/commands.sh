#!/usr/bin/env bash
# The film's thickness (both films) at the base case after the bond points' fix (CPU, 2026-12-21).
# A: the bilinear law, 900 m/s, 50 cells/d_p; B: the formation bound's search at 25 cells/d_p.
M=benchmarks/measured/2026-12-21-cpu-bilinear/film-thickness; R=/work/runs/film-t
if [ "$1" = A ]; then
  for t in 1 2 5 7; do
    warp-spray run scenarios/ti64-900-oxide-bond.toml --device cpu --set numerics.cells_per_diameter=50 --set output.rrd=false \
      --set film.particle_thickness_nm=$t --set film.substrate_thickness_nm=$t --out $R/bilinear-50-${t}nm --quiet > $M/bilinear-50-${t}nm.txt 2>&1
  done
else
  for t in 1 2 5 7; do
    warp-spray vcrit scenarios/ti64-900-oxide-bond.toml --criterion adhesion --set adhesion.separation_law=unbreakable \
      --set numerics.cells_per_diameter=25 --set film.particle_thickness_nm=$t --set film.substrate_thickness_nm=$t \
      --low-m-s 600 --high-m-s 1000 --tolerance-m-s 16 --device cpu --out $R/bound-25-${t}nm > $M/bound-25-${t}nm.txt 2>&1
    python -m benchmarks.adhesion_table --probes $R/bound-25-${t}nm > $M/bound-25-${t}nm-probes.txt 2>&1
  done
fi
