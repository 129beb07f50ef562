#!/usr/bin/env bash
# Continues the 3D default run of gpu_session.sh on the same, still-warm GPU machine
# (Warp already under /tmp/site; no carry needed):  bash benchmarks/gpu_resume.sh
set -uo pipefail
export PYTHONPATH=/tmp/site:$PWD PYTHONUNBUFFERED=1
[ -f /tmp/ti64_3d/checkpoint.h5 ] || { echo "gpu_resume.sh: no /tmp/ti64_3d/checkpoint.h5 (fresh machine?)" >&2; exit 1; }
timeout -s INT -k 25 $(( ${BUDGET_S:-570} - 25 )) python3 -m warp_spray.cli run scenarios/ti64-900.toml \
  --device cuda --out /tmp/ti64_3d --resume --set numerics.geometry=3d-quarter --set output.rrd=false \
  --set output.interval_ns=10 > "$OUT/ti64_3d_cuda_resumed.txt" 2>&1
echo "3D default (resumed) exit code $?"; tail -28 "$OUT/ti64_3d_cuda_resumed.txt"
