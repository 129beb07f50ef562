# Sourced on the GPU machine from the repo root after a call that carries .gpu/one
# (made here by `python benchmarks/pack_warp_one.py`):
#   source benchmarks/gpu_setup_one.sh && bash benchmarks/gpu_session.sh
# Unpacks Warp under /tmp/site, checks the library's checksum, puts Warp and this repo on
# PYTHONPATH and prints Warp's version and devices. Returns non-zero, saying why, on failure.
if [ ! -f /tmp/site/warp/bin/warp.so ]; then
  if [ ! -f .gpu/one/warp.so.xz ] || [ ! -f .gpu/one/warp-lite.tgz ]; then
    echo "gpu_setup_one.sh: .gpu/one is missing; carry it (python benchmarks/pack_warp_one.py makes it)" >&2
    return 1 2>/dev/null || exit 1
  fi
  mkdir -p /tmp/site/warp/bin && tar xzf .gpu/one/warp-lite.tgz -C /tmp/site &&
  python3 -c "import lzma, shutil, sys
with lzma.open('.gpu/one/warp.so.xz') as src, open('/tmp/site/warp/bin/warp.so', 'wb') as dst:
    shutil.copyfileobj(src, dst, 1 << 24)" &&
  (cd /tmp/site/warp/bin && echo "$(cat "$OLDPWD/.gpu/one/warp.so.sha256")  warp.so" | sha256sum -c --quiet) ||
  { echo "gpu_setup_one.sh: unpacking Warp failed" >&2; rm -f /tmp/site/warp/bin/warp.so; return 1 2>/dev/null || exit 1; }
fi
export PYTHONPATH=/tmp/site:$PWD${PYTHONPATH:+:$PYTHONPATH}
python3 -c "import warp; warp.init(); print('warp', warp.__version__, warp.get_devices())"
