"""The deposition-window figure (warp_spray.report.window): one point per case at its
(velocity, diameter), marked by its outcome; sweeps without adhesion draw nothing and say so."""

from pathlib import Path

import pytest

from warp_spray.report.load import Result, Sweep
from warp_spray.report.window import panel_title, window_figure


def _case(v: float, d: float, outcome: str | None, balance: float = 1.0) -> Result:
    summary = {"outcome": outcome, "bonded_fraction_of_contact": 0.3, "deposit_balance": balance} if outcome else {}
    params = {"projectile": {"velocity_m_s": v, "diameter_um": d, "material": {"name": "Ti-6Al-4V"}}}
    return Result(f"v{v}-d{d}", Path("x"), params, summary, {}, {})


def test_window_draws_each_outcome_and_skips_sweeps_without_one(tmp_path):
    pytest.importorskip("matplotlib")
    grid = {f"v{v}-d{d}": _case(v, d, "adhered" if v >= 800 else "rebounded", -0.5 if v > 900 else 0.9)
            for v in (600, 800, 1200) for d in (20, 30)}
    notes: list[str] = []
    path = window_figure([Sweep("w", tmp_path, {}, grid)], tmp_path, notes)
    assert path is not None and path.stat().st_size > 1000
    import matplotlib.image as mpimg
    assert mpimg.imread(path).shape[0] > 100
    notes = []
    assert window_figure([Sweep("bare", tmp_path, {}, {"a": _case(600, 30, None)})], tmp_path, notes) is None
    assert any("no adhesion outcome" in n for n in notes)


def test_panel_title_names_the_bond_law_and_resolution(tmp_path):
    """A window of unbreakable bonds is titled as the formation bound; the default law as bilinear."""
    case = _case(800, 30, "adhered")
    case.params.update({"adhesion": {"separation_law": "unbreakable"}, "numerics": {"cells_per_diameter": 25}})
    title = panel_title(Sweep("w", tmp_path, {}, {"a": case}))
    assert title.splitlines() == ["Ti-6Al-4V, no film", "unbreakable bonds: the formation bound, 25 cells/d_p"]
    assert panel_title(Sweep("w", tmp_path, {}, {"a": _case(800, 30, "adhered")})).splitlines()[1] == "bilinear bonds"
