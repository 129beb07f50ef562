"""The disk a run needs, estimated before it starts (warp_spray.disk_estimate), and the
refusal of a run or a sweep whose outputs cannot fit (on 2026-12-21 an angle sweep filled a
64 GiB disk after 280 s of GPU time: every case failed with ENOSPC)."""

from pathlib import Path

import h5py
import pytest

from warp_spray import cli, disk_estimate
from warp_spray.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
SMALL = ["numerics.cells_per_diameter=6", "numerics.end_time_ns=1", "output.interval_ns=1", "output.rrd=false"]


def test_a_snapshot_costs_what_the_estimate_says_per_point(tmp_path):
    """A model with every capability that adds a dataset (film and damage, bonds) writes
    exactly snapshot_bytes_per_point() bytes of data per material point into a snapshot."""
    out = tmp_path / "run"
    args = ["run", str(ROOT / "scenarios" / "ti64-900-oxide-bond.toml"), "--device", "cpu", "--quiet",
            "--out", str(out), *[a for s in SMALL for a in ("--set", s)], "--set", "adhesion.max_time_ns=1"]
    assert cli.main(args) == 0
    with h5py.File(out / "result.h5", "r") as f:
        n = int(f["summary"].attrs["n_particles"])
        snap = f["snapshots"]["000000"]
        data = sum(snap[k].nbytes for k in snap)
    assert data == n * disk_estimate.snapshot_bytes_per_point()


def test_snapshot_count_follows_the_cadence_and_adhesion_cap():
    scn = load_scenario(ROOT / "scenarios" / "ti64-900.toml", ["output.snapshot_every=10"])
    # 60 ns at 1 ns: outputs 1..60 after t = 0; t = 0, 10, 20, ..., 60 and the last: at most 8
    assert scn.numerics.end_time_ns == 60 and scn.output.interval_ns == 1
    assert disk_estimate.snapshot_count(scn) == 8
    bond = load_scenario(ROOT / "scenarios" / "ti64-900-bond.toml", ["output.snapshot_every=10"])
    assert disk_estimate.snapshot_count(bond) == int(bond.adhesion.max_time_ns / bond.output.interval_ns) // 10 + 2


def test_a_run_that_cannot_fit_is_refused_before_anything_is_written(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(disk_estimate, "free_bytes", lambda _: 1000)  # bytes: below even this tiny run's need
    out = tmp_path / "run"
    args = ["run", str(ROOT / "scenarios" / "ti64-900.toml"), "--device", "cpu", "--quiet", "--out", str(out),
            *[a for s in SMALL for a in ("--set", s)]]
    assert cli.main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "output.snapshot_every: this run's outputs" in err[0] and "GiB free under" in err[0]
    assert not out.exists()


def test_a_sweep_that_cannot_fit_is_refused_before_anything_is_written(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(disk_estimate, "free_bytes", lambda _: 1000)  # bytes: below even this tiny run's need
    sweep = tmp_path / "s.toml"
    sweep.write_text(f'[sweep]\nname = "s"\nbase = "{ROOT / "scenarios" / "ti64-900.toml"}"\n'
                     f'[set]\n' + "".join(f'"{k}" = {v}\n' for k, v in (s.split("=") for s in SMALL)) +
                     '[axes]\n"projectile.velocity_m_s" = [600, 900]\n')
    out = tmp_path / "sweeps"
    assert cli.main(["sweep", str(sweep), "--out", str(out), "--device", "cpu", "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "these 2 runs' outputs" in err[0] and "(the largest: " in err[0]
    assert not any(out.rglob("*"))   # the output folder is made first; nothing is written in it
