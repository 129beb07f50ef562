"""The deposition window: each impact's outcome over impact velocity and particle diameter
(the study's Table 2 axes), one panel per sweep (e.g. without and with the oxide film).
Drawn from every sweep whose cases carry the adhesion outcome (warp_spray.measure.outcome):
adhered as filled circles, rebounded as crosses, undecided as open squares; an impact that
erodes the target (warp_spray.vcrit.criteria.erosion: deposit balance <= 0) is ringed by a
triangle, so the window runs from the first adhered velocity to the first eroding one. The
label beside a point is its bonded fraction of the largest contact area; each panel's title
names the bonds' separation law and the resolution, so a formation bound (unbreakable bonds,
docs/bonding.md) is not read as a prediction. matplotlib, imported lazily."""

from __future__ import annotations

from pathlib import Path

from warp_spray.md.plots import _pyplot as pyplot, _save as save_png
from warp_spray.report.load import Sweep
from warp_spray.vcrit.criteria import EROSION_BALANCE

VELOCITY, DIAMETER = "projectile.velocity_m_s", "projectile.diameter_um"
STYLE = {"adhered": dict(marker="o", color="C2"), "rebounded": dict(marker="x", color="C3"),
         "undecided": dict(marker="s", color="0.5", facecolors="none")}
ERODING = dict(marker="^", s=160, facecolors="none", edgecolors="C1", linewidths=1.5)


LAW_TITLES = {"bilinear": "bilinear bonds", "unbreakable": "unbreakable bonds: the formation bound"}


def panel_title(sw: Sweep) -> str:
    """The sweep's label, then its bonds' separation law and cells/d_p (from its first case)."""
    r = next(iter(sw.cases.values()))
    law = r.value("adhesion.separation_law") or "bilinear"
    cells = r.value("numerics.cells_per_diameter")
    return f"{sw.label}\n{LAW_TITLES.get(law, law)}" + (f", {cells:g} cells/d_p" if isinstance(cells, (int, float)) else "")


def window_figure(sweeps: list[Sweep], out: Path, notes: list[str]) -> Path | None:
    plt = pyplot()
    if plt is None:
        return None
    panels = [sw for sw in sweeps if any("outcome" in r.summary for r in sw.cases.values())]
    if not panels:
        if sweeps:
            notes.append("no adhesion outcome in any sweep (adhesion off); no deposition-window figure")
        return None
    fig, axs = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 4.2), squeeze=False, sharey=True,
                            layout="constrained")
    for ax, sw in zip(axs[0], panels):
        seen = set()
        for r in sw.cases.values():
            o = str(r.summary.get("outcome", "undecided"))
            v, d = r.value(VELOCITY), r.value(DIAMETER)
            style = dict(STYLE.get(o, STYLE["undecided"]))
            if "facecolors" in style:
                style["edgecolors"] = style.pop("color")
            ax.scatter([v], [d], s=60, label=o if o not in seen else None, **style)
            seen.add(o)
            if float(r.summary.get("deposit_balance", 1.0)) <= EROSION_BALANCE:
                ax.scatter([v], [d], label="eroding" if "eroding" not in seen else None, **ERODING)
                seen.add("eroding")
            frac = r.summary.get("bonded_fraction_of_contact")
            if frac is not None:
                ax.annotate(f"{frac:.2f}", (v, d), textcoords="offset points", xytext=(5, 5), fontsize=7)
        ax.set(xlabel="impact velocity [m/s]", ylabel="particle diameter [um]", title=panel_title(sw))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("deposition window: outcome of each impact (label: bonded fraction of the contact)")
    path = out / "deposition_window.png"
    save_png(fig, path)
    plt.close(fig)
    return path
