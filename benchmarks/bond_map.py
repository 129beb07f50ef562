"""Where on the particle do bonds form? The bonded bond points by their place on the surface.

    python -m benchmarks.bond_map RESULT.h5 [RESULT.h5 ...] [--bins N] [--exposure Y]

For each axisymmetric result with adhesion and snapshots: the particle's lower hemisphere (its
bond points facing the substrate, docs/bonding.md) in N bins of the initial distance from the axis r0 (0 to the
particle's radius), and per bin the share of the surface area (rings of 2 pi r0 per unit of
arc, each bond point standing for an equal arc) that was bonded at any snapshot, and at the
snapshot with the most bonded area. Comparing the columns of one case at several resolutions
shows where a bonded area that does not converge gains or loses. Reads the snapshots'
positions, material ids and bonded flags (warp_spray.measure.meter.snapshot_fields); a bond
that forms and breaks between two snapshots is not seen.

With --exposure Y: also the share of that hemisphere whose surface ever stretched past Bay's
exposure Y = 1 - A0/A, measured from the bond points' own positions (each point's ring,
2 pi r times half the distance between its two neighbours, against its value at t = 0): the
exposure the surface reached, whether or not it was in contact then.
"""

from __future__ import annotations

import argparse

import h5py
import numpy as np


def ring_areas(x: np.ndarray) -> np.ndarray:
    """Area per radian of the ring each bond point stands for, r times half the distance between
    its neighbours along the surface [um^2] (the points ordered along the meridian)."""
    after = np.concatenate([x[1:], x[-1:]])
    before = np.concatenate([x[:1], x[:-1]])
    return x[:, 0] * 0.5 * np.linalg.norm(after - before, axis=1)


def bond_map(path: str, bins: int, exposure: float | None) -> tuple[str, np.ndarray, np.ndarray, float, float]:
    """(label, share ever bonded per bin, share bonded at the peak per bin, particle radius,
    the hemisphere's area share whose exposure ever passed `exposure`, or nan without one)."""
    with h5py.File(path, "r", locking=False) as f:
        snaps = f["snapshots"]
        keys = sorted(snaps.keys())
        first = snaps[keys[0]]
        if "bonded" not in first:
            raise SystemExit(f"{path}: no adhesion points (adhesion off)")
        material = first["material"][:]
        bond_material = int(material.max()) - 1   # bond points, then anchors (warp_spray.parts.bond_parts)
        meridian = np.nonzero(material == bond_material)[0]   # all bond points, pole to pole
        x0 = first["position"][:][meridian].astype(np.float64)
        lower = x0[:, 2] < 0.5 * (x0[:, 2].min() + x0[:, 2].max())   # the hemisphere facing the substrate
        bonds, r0 = meridian[lower], x0[lower, 0]
        held = np.array([snaps[k]["bonded"][:][bonds] > 0 for k in keys])
        a0 = ring_areas(x0)
        y_max = np.zeros(len(meridian))
        for k in keys:
            a = ring_areas(snaps[k]["position"][:][meridian].astype(np.float64))
            y_max = np.maximum(y_max, 1.0 - a0 / np.maximum(a, 1e-30))
        y_max = y_max[lower]
        meta = f["metadata"].attrs
        h = float(meta["cell_size_um"])
    ring = 2.0 * np.pi * r0              # area per unit of arc: each bond point stands for one arc spacing
    radius = float(r0.max())
    edges = np.linspace(0.0, radius * (1.0 + 1e-6), bins + 1)
    which = np.digitize(r0, edges) - 1
    peak = int(np.argmax(held @ ring))
    ever = held.any(axis=0)
    total = np.bincount(which, ring, bins)
    share_ever = np.bincount(which, ring * ever, bins) / np.where(total > 0, total, 1.0)
    share_peak = np.bincount(which, ring * held[peak], bins) / np.where(total > 0, total, 1.0)
    label = f"{path} ({len(bonds)} bond points below the equator, cell {h:.3g} um)"
    exposed = float((ring * (y_max > exposure)).sum() / ring.sum()) if exposure is not None else float("nan")
    return label, share_ever, share_peak, radius, exposed


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("results", nargs="+")
    p.add_argument("--bins", type=int, default=10, help="bins of r0 from the axis to the particle's radius (default 10)")
    p.add_argument("--exposure", type=float, default=None, help="Bay's threshold exposure Y' for the exposed share")
    args = p.parse_args(argv)
    maps = [bond_map(path, args.bins, args.exposure) for path in args.results]
    for i, (label, *_rest) in enumerate(maps):
        extra = f"; share whose exposure passed {args.exposure:g}: {maps[i][4]:.3f}" if args.exposure is not None else ""
        print(f"[{i}] {label}{extra}")
    radius = maps[0][3]
    head = "r0 [um]        " + "".join(f" [{i}] ever  peak" for i in range(len(maps)))
    print(head)
    for b in range(args.bins):
        lo, hi = b * radius / args.bins, (b + 1) * radius / args.bins
        row = "".join(f"    {m[1][b]:5.3f} {m[2][b]:5.3f}" for m in maps)
        print(f"{lo:5.2f}-{hi:5.2f}    {row}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
