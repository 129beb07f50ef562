#!/usr/bin/env bash
# Continues the 3D default run of gpu_session.sh on the same, still-warm GPU machine
# (Warp already under /tmp/site; no carry needed):  bash benchmarks/gpu_resume.sh
set -uo pipefail
export PYTHONPATH=/tmp/site:$PWD PYTHONUNBUFFERED=1
[ -f /tmp/ti64_3d/checkpoint.h5 ] || { echo "gpu_resume.sh: no /tmp/ti64_3d/checkpoint.h5 (fresh machine?)" >&2; exit 1; }
bash benchmarks/gpu_3d_default.sh "${BUDGET_S:-570}" "$OUT/ti64_3d_cuda_resumed.txt" --resume
