"""The substrate's supports sit on its own edges at every size and resolution.

The substrate's bottom is fixed and its side on rollers (warp_spray.builder.boundary_masks),
on the node planes through its edges (geometry.resolve_geometry rounds them to whole cells).
Those planes used to be found by comparing node positions built from the float32 grid origin
with a tolerance of a millionth of a cell, which the origin's rounding exceeds at some
sizes: at 20 um and 25 cells/d_p the fixed bottom fell one node plane below the substrate,
and the impact's books lost 0.77 % of E0 (0.07 % at 30 um). The selection is a question of
node indices, so it is checked by index here, over the diameters and resolutions a user runs.
"""

import numpy as np
import pytest

from kernels.grid import FIX_R, FIX_X, FIX_Y, FIX_Z
from warp_spray import builder
from warp_spray.geometry import resolve_geometry
from warp_spray.scenario import load_scenario

FIXED = int(FIX_X) | int(FIX_Y) | int(FIX_Z)
TARGET = 1


@pytest.mark.parametrize("geometry,mirror,planar", [("axisymmetric", (True, False), True),
                                                    ("3d-full", (False, False), False)])
def test_fixed_bottom_and_rollers_lie_on_the_substrate_edges(geometry, mirror, planar):
    cases = [(d, c) for d in (10, 20, 25, 30, 40, 50, 60) for c in (12, 25, 50, 100, 200, 300)]
    if not planar:
        cases = [(20, 25), (30, 12), (40, 25)]   # a 3D grid of nodes costs memory: a few, the
        # axisymmetric failure among them
    for d, cells in cases:
        scn = load_scenario("scenarios/ti64-900.toml", [f"projectile.diameter_um={d}",
                                                        f"numerics.cells_per_diameter={cells}",
                                                        f"numerics.geometry={geometry}"])
        geo = resolve_geometry(scn)
        grid = builder.grid_for(scn, geo, mirror, planar)
        bc, _share, _r = builder.boundary_masks(grid, geo, 2, planar, False)
        k = np.arange(grid.n_nodes)
        i, j, l = k // (grid.ny * grid.nz), (k // grid.nz) % grid.ny, k % grid.nz
        i0 = 0 if mirror[0] else grid.nx // 2      # node index of x = 0 (make_grid)
        j0 = 0 if (planar or mirror[1]) else grid.ny // 2
        l0 = int(round(-float(grid.origin[2]) / grid.h))   # node index of z = 0
        n_h = int(round(geo.substrate_height / grid.h))
        n_r = int(round(geo.substrate_radius / grid.h))
        case = f"d = {d} um, {cells} cells/d_p, {geometry}"
        bottom = l == l0 - n_h
        assert np.all(bc[TARGET, bottom] & FIXED == FIXED), f"{case}: the substrate's bottom plane is not fixed"
        assert not np.any(bc[TARGET, l == l0 - n_h + 1] & int(FIX_Z)), f"{case}: the plane above the bottom is fixed"
        r_cells = np.hypot(i - i0, j - j0)
        on_side = (np.abs(r_cells - n_r) < 1e-9) & (l >= l0 - n_h)
        assert on_side.any() and np.all(bc[TARGET, on_side] & int(FIX_R)), f"{case}: the side's nodes are not on rollers"
        assert not np.any(bc[TARGET, r_cells < n_r - 0.5] & int(FIX_R)), f"{case}: rollers inside the substrate"
