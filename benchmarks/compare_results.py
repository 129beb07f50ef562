"""Compare the measured series of two result files, e.g. the same case on CPU and CUDA.

    python -m benchmarks.compare_results cpu/result.h5 cuda/result.h5

For each measured series this prints the largest difference over the run relative to the
series' scale (its largest magnitude in the reference) and the relative difference of the
final value. Series are compared at equal sample times; both runs must have written them at
the same output times (same scenario and output interval), otherwise the comparison stops
with a message. The time step is computed on the device from the state, so two devices may
take slightly different steps: samples are matched by time, not by step index.

What "equal within float32 tolerance" means for a whole plastic impact depends on how much
the run amplifies round-off. `--baseline B.h5` adds that yardstick: B is the reference case
rerun on the same device with the impact velocity changed in its last float32 digit
(e.g. 900 -> 900.0001 m/s, 1.1e-7 relative), and its column shows the spread one ulp of
input produces. A device difference well inside a small multiple of it is round-off.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from warp_spray.io import read_result

TIME_MATCH_NS = 1e-3  # output times are multiples of the interval; a mismatch above this is a different schedule


def compare(ref_path: str, other_path: str) -> list[tuple[str, float, float]]:
    """(name, max |diff| / max |ref|, |final diff| / max |ref|) for every common series."""
    ref, oth = read_result(ref_path, load_fields=False), read_result(other_path, load_fields=False)
    rows = []
    for name in sorted(set(ref["series"]) & set(oth["series"])):
        a, b = ref["series"][name], oth["series"][name]
        n = min(len(a["time"]), len(b["time"]))
        if len(a["time"]) != len(b["time"]):
            print(f"compare_results: {name!r} has {len(a['time'])} and {len(b['time'])} samples; "
                  f"comparing the first {n}", file=sys.stderr)
        if n == 0:
            continue
        if np.abs(a["time"][:n] - b["time"][:n]).max() > TIME_MATCH_NS:
            sys.exit(f"compare_results: series {name!r} was sampled at different times in the two files")
        va, vb = a["value"][:n], b["value"][:n]
        scale = float(np.abs(va).max()) or 1.0
        rows.append((name, float(np.abs(va - vb).max()) / scale, float(abs(va[-1] - vb[-1])) / scale))
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("reference")
    ap.add_argument("other")
    ap.add_argument("--baseline", metavar="B.h5",
                    help="the reference rerun with a one-ulp input change, for the round-off spread")
    args = ap.parse_args(argv)
    rows = compare(args.reference, args.other)
    spread = None if args.baseline is None else {n: w for n, w, _ in compare(args.reference, args.baseline)}
    head, rule = "| series | max diff / scale | final diff / scale |", "|---|---|---|"
    if spread is not None:
        head, rule = head + " one-ulp spread (max) |", rule + "---|"
    print(head + "\n" + rule)
    for name, worst, final in rows:
        line = f"| {name} | {worst:.2e} | {final:.2e} |"
        if spread is not None:
            line += f" {spread[name]:.2e} |" if name in spread else " - |"
        print(line)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
