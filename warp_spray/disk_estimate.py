"""What a run writes to disk, from its sizes alone, and a refusal before a run (or a sweep)
whose outputs cannot fit on the disk of its output folder.

On 2026-12-21 ten 3D half-domain cases of an angle sweep (9.7 million points each, a
snapshot every 10th output) filled a 64 GiB disk after about 280 s of GPU time: every case
failed with ENOSPC, and the time was lost. The largest parts of a result are its snapshots
(every per-point dataset, in the units and types they are stored in) and the checkpoint
(every state field), which is replaced atomically, so two can exist for a moment. The series
and metadata are small beside them and are left out.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np

from warp_spray.errors import ScenarioError

# Refuse above this share of what is free: the rest is the series, the XDMF sidecar, the
# recording and whatever else writes to the same disk meanwhile.
USABLE_FRACTION = 0.9


def _sample(dtype) -> np.ndarray:
    """One point's value of a Warp dtype as a numpy array of shape (1, ...)."""
    import warp as wp

    shape = getattr(dtype, "_shape_", ())
    scalar = getattr(dtype, "_wp_scalar_type_", dtype)
    np_type = {float: np.float32, int: np.int32}.get(scalar) or wp.dtype_to_numpy(scalar)  # Warp's aliases
    return np.zeros((1, *shape), dtype=np_type)


def snapshot_bytes_per_point() -> int:
    """Bytes one material point adds to one snapshot, at most: every snapshot dataset any model
    writes (warp_spray.fields.snapshot_outputs with every capability, plus the derived ones),
    each as its conversion stores it."""
    from warp_spray.fields import DERIVED_OUTPUTS, POINT_FIELDS

    total = sum(o.convert(_sample(f.dtype)).nbytes for f in POINT_FIELDS for o in f.outputs)
    return total + sum(len(items) for items in DERIVED_OUTPUTS.values())  # int8 marks


def checkpoint_bytes_per_point() -> int:
    """Bytes one material point adds to a checkpoint: one copy of every state field."""
    from warp_spray.fields import POINT_FIELDS

    return sum(f.nbytes for f in POINT_FIELDS if f.role == "state")


def snapshot_count(scn) -> int:
    """Snapshots a run writes at most: at t = 0, every `output.snapshot_every`-th output and
    the last, to adhesion's time cap when adhesion runs on past the end time."""
    end = scn.adhesion.max_time_ns if scn.adhesion.enabled else scn.numerics.end_time_ns
    outputs = math.ceil(end / scn.output.interval_ns - 1e-9)
    return outputs // scn.output.snapshot_every + 2


def output_bytes(scn, n_points: int) -> int:
    """Disk a run's result and checkpoints need at most [bytes]."""
    snaps = snapshot_count(scn) * n_points * snapshot_bytes_per_point()
    ckpt = 2 * n_points * checkpoint_bytes_per_point() if scn.numerics.checkpoint_interval_steps else 0
    return snaps + ckpt


def free_bytes(out_dir: Path) -> int | None:
    """Free bytes on the disk that holds out_dir (or its nearest existing parent); None where
    the file system reports no capacity at all (sysfs, procfs: nothing can be written there,
    and the output folder's own check says so)."""
    p = Path(out_dir).resolve()
    while not p.exists():
        p = p.parent
    usage = shutil.disk_usage(p)
    return usage.free if usage.total > 0 else None


def refuse_if_disk_short(runs: list[tuple[object, int]], out_dir: Path) -> int:
    """Raise ScenarioError (exit 2, one line) when the outputs of ``runs`` ((scenario, material
    points) pairs, all written under out_dir) do not fit in what is free there. Returns the
    estimate [bytes]."""
    sizes = [output_bytes(scn, n) for scn, n in runs]
    need = sum(sizes)
    free = free_bytes(out_dir)
    if free is None or need <= USABLE_FRACTION * free:
        return need
    scn, n = runs[sizes.index(max(sizes))]
    what = (f"these {len(runs)} runs' outputs need up to {need / 2**30:.1f} GiB (the largest: "
            if len(runs) > 1 else f"this run's outputs need up to {need / 2**30:.1f} GiB (")
    raise ScenarioError(
        f"output.snapshot_every: {what}{snapshot_count(scn)} snapshots of {n:,} material points and its "
        f"checkpoints), {free / 2**30:.1f} GiB free under {out_dir}: raise output.snapshot_every (snapshots are "
        f"taken at t = 0, every snapshot_every-th output and the last), lower numerics.cells_per_diameter, "
        f"or free space")
