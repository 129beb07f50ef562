"""Scenario -> Model + initial State, for the axisymmetric and the 3D formulations.

Geometry (internal units, um): the substrate top is the plane z = 0; the
substrate is a cylinder of the given radius and height below it. The projectile
starts `initial_gap_cells` cells above it, moving in -z. Material points sit on
a lattice of spacing s = h / particles_per_cell aligned with the grid cells
(particles_per_cell per cell and direction). A point's volume is s^3 in 3D and
r s^2 per radian in r-z. Formulation-specific: which lattice, the grid's extent
and mirror planes, and the measure that turns modelled sums into whole bodies.
"""

from __future__ import annotations

import math

import numpy as np
import warp as wp

from kernels.grid import FIX_R, FIX_X, FIX_Y, FIX_Z
from kernels.params import SEPARATION_LAWS, BondParams, ContactParams, Grid, Material
from warp_spray import eos, units
from warp_spray.errors import ScenarioError
from warp_spray.fields import MODEL_FIELDS, bytes_per_node, bytes_per_point
from warp_spray.geometry import Geometry, resolve_geometry
from warp_spray.model import (
    BODY_PROJECTILE,
    BODY_TARGET,
    BondSet,
    Clock,
    Model,
    Part,
    PointArrays,
    State,
)
from warp_spray.parts import BOND_LAWS, assemble_parts

# Grid margins [cells]: beyond the outermost material, so a stencil never leaves the grid
# (a quadratic B-spline reaches 1.5 cells) and the fixed bottom has a node layer below it.
MARGIN_CELLS = 4
# Headroom above the projectile's start for a rebound, in projectile diameters.
REBOUND_HEADROOM_DIAMETERS = 0.5
# A body with less than this fraction of a node's mass does not take part in contact there:
# its centroid and normal are set by a sliver of one particle's weight.
CONTACT_PRESENCE_FRACTION = 1.0e-3
# Radial room for the splat over a rigid wall, in projectile diameters from the axis.
WALL_SPLAT_RADIUS_DIAMETERS = 2.0
# formulation -> (mirror planes x = 0, y = 0; measure: modelled sums -> whole bodies)
FORMULATIONS = {
    "axisymmetric": ((True, False), 2.0 * math.pi),
    "3d-quarter": ((True, True), 4.0),
    "3d-half": ((False, True), 2.0),   # the mirror plane y = 0 holds an oblique impact's velocity
    "3d-full": ((False, False), 1.0),
}


def memory_estimate(n_particles: int, n_nodes: int, n_bodies: int) -> int:
    """Device memory [bytes] a model of this size needs (warp_spray.fields tables)."""
    return n_particles * bytes_per_point() + n_nodes * bytes_per_node(n_bodies)


def free_memory(device: str) -> int | None:
    """Free memory [bytes] of a Warp device (CPU: available RAM), None if unknown."""
    dev = wp.get_device(device)
    if dev.is_cuda:
        return int(dev.free_memory)
    try:
        import os

        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def check_memory(need: int, device: str, n: int, n_nodes: int) -> None:
    free = free_memory(device)
    if free is not None and need > 0.9 * free:
        raise ScenarioError(
            f"numerics.cells_per_diameter: this model ({n} material points, {n_nodes} grid nodes) needs "
            f"{need / 2**30:.1f} GiB on {device}, which has {free / 2**30:.1f} GiB free; lower "
            "numerics.cells_per_diameter or the target size, or use numerics.geometry = \"axisymmetric\"")


# The bond's penalty stiffness K = E / (TIE_STIFFNESS_CELLS h): an interface as stiff as that many
# cells of the metal. Its elastic opening at the bond strength, sigma h / E, is < 1 % of a cell
# (Ti-6Al-4V: 0.86 GPa / 114 GPa), and the tie is softer than the metal's own cells, so the
# time step the metal sets keeps it stable.
TIE_STIFFNESS_CELLS = 1.0
# A bond forms at a bond point whose stencil weight on contact nodes is at least this: most of
# its support is where the two bodies touch.
BOND_CONTACT_FRACTION = 0.5


def bond_set(scn, specs, parts, x0: np.ndarray, film_t: np.ndarray, vol0: np.ndarray, h: float,
             device: str) -> BondSet | None:
    """The adhesion points' model arrays and parameters (kernels.adhesion), if adhesion is on."""
    if not scn.adhesion.enabled:
        return None
    from scipy.spatial import cKDTree

    from warp_spray.kernel_materials import material_params

    ad, pj = scn.adhesion, scn.projectile
    bond = next(p for p in parts if p.law == BOND_LAWS[0])
    anchor = next(p for p in parts if p.law == BOND_LAWS[1])
    metal = next(p for p in parts if p.body == BODY_PROJECTILE and p.law not in BOND_LAWS
                 and not specs[parts.index(p)].is_film)
    host_pts = x0[metal.first:metal.first + metal.count]
    _, nearest = cKDTree(host_pts).query(x0[bond.first:bond.first + bond.count])
    bp = BondParams()
    bp.threshold_exposure = ad.threshold_surface_exposure
    bp.extrusion_ratio = ad.extrusion_pressure_ratio
    bp.strength_factor = ad.strength_factor
    bp.critical_opening = ad.critical_opening_nm * units.UM_PER_NM
    bp.energy_factor = ad.fracture_energy_factor
    bp.fracture_energy = pj.material.bond_fracture_energy_J_m2 * units.NJ_UM2_PER_J_M2
    youngs = material_params(pj.material, pj.law, 0.0, False)
    bp.stiffness = 9.0 * youngs.kappa * youngs.mu / (3.0 * youngs.kappa + youngs.mu) / (TIE_STIFFNESS_CELLS * h)
    bp.contact_fraction = BOND_CONTACT_FRACTION
    bp.film_body0 = 1 if scn.film.particle_thickness_nm > 0.0 else 0
    bp.film_body1 = 1 if scn.film.substrate_thickness_nm > 0.0 else 0
    bp.separation = SEPARATION_LAWS.index(ad.separation_law)
    film_idx = np.nonzero(film_t > 0.0)[0].astype(np.int32)
    film_area = (vol0[film_idx] / film_t[film_idx]).astype(np.float32)
    areas = specs[parts.index(bond)].areas
    return BondSet(first_bond=bond.first, first_anchor=anchor.first, count=bond.count, params=bp,
                   area0=wp.array(areas.astype(np.float32), dtype=float, device=device),
                   host=wp.array((metal.first + nearest).astype(np.int32), dtype=wp.int32, device=device),
                   film_index=wp.array(film_idx, dtype=wp.int32, device=device),
                   film_area=wp.array(film_area, dtype=float, device=device))


def p_wave_speed(m: Material) -> float:
    """sqrt((kappa + 4/3 mu) / rho) [um/ns]."""
    return math.sqrt((m.kappa + 4.0 * m.mu / 3.0) / m.rho0)


def wave_speed(scn, materials_laws) -> float:
    """The wave speed of the time step [um/ns]: the largest P-wave speed of the parts' materials
    (kernels.params.Material, kernel law name) at rest, and with the Mie-Grueneisen laws ("-mg")
    also at the compression of a planar impact (warp_spray.eos.cfl_wave_speed), where the
    Hugoniot has stiffened."""
    c = max(p_wave_speed(m) for m, _ in materials_laws)
    v0 = units.m_s_to_um_ns(scn.projectile.velocity_m_s)
    mg = [eos.cfl_wave_speed(m, v0) for m, law in materials_laws if law.endswith("-mg")]
    return max([c, *mg])


def make_grid(geo: Geometry, r_extent: float, z_low: float, z_high: float, mirror, planar: bool) -> Grid:
    """A grid covering [0 or -r_extent, r_extent]^2 x [z_low, z_high] plus margins, z = 0 on a node plane."""
    h = geo.h
    j0 = int(math.ceil(-z_low / h)) + MARGIN_CELLS      # node index of z = 0
    n_half = int(math.ceil(r_extent / h)) + MARGIN_CELLS
    grid = Grid()
    grid.h = h
    grid.inv_h = 1.0 / h
    grid.nz = j0 + int(math.ceil(z_high / h)) + MARGIN_CELLS
    grid.nx = n_half if mirror[0] else 2 * n_half + 1
    grid.ny = 1 if planar else (n_half if mirror[1] else 2 * n_half + 1)
    ox = 0.0 if mirror[0] else -n_half * h
    oy = 0.0 if (planar or mirror[1]) else -n_half * h
    grid.origin = wp.vec3(ox, oy, -j0 * h)
    grid.n_nodes = grid.nx * grid.ny * grid.nz
    grid.sym_x = 1 if mirror[0] else 0
    grid.sym_y = 1 if (mirror[1] and not planar) else 0
    return grid


def node_positions(grid: Grid, on_lattice: bool = False) -> np.ndarray:
    """(n_nodes, 3) node positions in flat order k = (i * ny + j) * nz + l. With on_lattice, the
    origin is put back on its lattice in float64 (a whole number of cells from 0 along each axis,
    make_grid), where grid.origin holds it rounded to float32: for selecting node planes by
    position. The float32 origin can be off by more than any tolerance small against h (a
    millionth of a cell is 3e-7 um at 100 cells/d_p and 30 um, the float32 rounding of a 45 um
    origin up to 3e-6 um), which put the fixed bottom one node plane below the substrate at some
    diameters and resolutions (e.g. 20 um at 25 cells/d_p) until 2026-12-21."""
    i, j, l = np.meshgrid(np.arange(grid.nx), np.arange(grid.ny), np.arange(grid.nz), indexing="ij")
    o = np.array(grid.origin, dtype=np.float64)
    if on_lattice:
        o = np.round(o / grid.h) * grid.h
    return o + grid.h * np.stack([i.ravel(), j.ravel(), l.ravel()], axis=1)


def boundary_masks(grid: Grid, geo: Geometry, n_bodies: int, planar: bool, has_wall: bool):
    """(FIX_* bits per body and node, node share, node distance from the axis)."""
    node_r = np.hypot(*node_positions(grid)[:, :2].T)   # as the kernels place the nodes (float32 origin)
    nodes = node_positions(grid, on_lattice=True)         # for the planes: exact multiples of h
    eps = 1e-6 * geo.h
    share = np.ones(grid.n_nodes)
    bc = np.zeros((n_bodies, grid.n_nodes), dtype=np.int32)
    if grid.sym_x:
        plane = np.abs(nodes[:, 0]) < eps
        bc[:, plane] |= int(FIX_X)  # axis / mirror plane x = 0
        share[plane] *= 0.5
    if grid.sym_y:
        plane = np.abs(nodes[:, 1]) < eps
        bc[:, plane] |= int(FIX_Y)  # mirror plane y = 0
        share[plane] *= 0.5
    if planar:
        bc[:, :] |= int(FIX_Y)  # no out-of-plane motion in r-z
    if not has_wall:
        bottom = nodes[:, 2] <= -geo.substrate_height + eps
        bc[BODY_TARGET, bottom] |= int(FIX_X) | int(FIX_Y) | int(FIX_Z)  # fixed bottom
        rollers = np.hypot(nodes[:, 0], nodes[:, 1]) >= geo.substrate_radius - eps
        bc[BODY_TARGET, rollers] |= int(FIX_R)  # cylindrical side on rollers
    return bc, share, node_r


def contact_params(scn, has_wall: bool) -> ContactParams:
    cp = ContactParams()
    cp.friction = scn.contact.friction_coefficient
    cp.wall_friction = scn.contact.wall_friction_coefficient
    cp.friction_heat_fraction = scn.contact.friction_heat_fraction
    cp.wall_z = 0.0
    cp.has_wall = 1 if has_wall else 0
    cp.presence_fraction = CONTACT_PRESENCE_FRACTION
    return cp


def grid_for(scn, geo: Geometry, mirror, planar: bool) -> Grid:
    """The grid of a build: the substrate (over a rigid wall, room for the splat) and the
    projectile with headroom for a rebound."""
    pj, has_wall = scn.projectile, scn.target.kind == "rigid-wall"
    r_extent = geo.substrate_radius if not has_wall else WALL_SPLAT_RADIUS_DIAMETERS * pj.diameter_um
    r_extent = max(r_extent, geo.projectile_radius)
    z_low = -geo.substrate_height if not has_wall else 0.0
    z_high = geo.gap + geo.projectile_length + REBOUND_HEADROOM_DIAMETERS * pj.diameter_um
    return make_grid(geo, r_extent, z_low, z_high, mirror, planar)


def build(scn, device: str) -> tuple[Model, State, Clock]:
    """Build the model of a scenario in its numerics.geometry and its state at t = 0."""
    formulation = scn.numerics.geometry
    mirror, measure = FORMULATIONS[formulation]
    planar = formulation == "axisymmetric"
    geo = resolve_geometry(scn)
    pj, tg = scn.projectile, scn.target
    h, s = geo.h, geo.spacing
    has_wall = tg.kind == "rigid-wall"

    specs = assemble_parts(scn, geo, mirror, planar)
    parts, first = [], 0
    for i, sp in enumerate(specs):  # one material row per part
        parts.append(Part(sp.name, first, len(sp.points), sp.body, i, sp.law))
        first += len(sp.points)
    n = first
    cat = lambda f: np.concatenate([f(sp) for sp in specs])  # noqa: E731
    x0 = cat(lambda sp: sp.points)
    body = cat(lambda sp: np.full(len(sp.points), sp.body)).astype(np.int32)
    mat_id = np.concatenate([np.full(p.count, p.material_id) for p in parts]).astype(np.int32)
    vol0 = cat(lambda sp: sp.vol0)
    mats = [sp.material for sp in specs]
    rho = np.array([m.rho0 for m in mats], dtype=np.float64)
    mass = (vol0 * rho[mat_id]).astype(np.float32)

    grid = grid_for(scn, geo, mirror, planar)
    n_bodies = 1 if has_wall else 2

    need = memory_estimate(n, grid.n_nodes, n_bodies)
    check_memory(need, device, n, grid.n_nodes)
    bc, share, node_r = boundary_masks(grid, geo, n_bodies, planar, has_wall)

    c = wave_speed(scn, [(sp.material, sp.law) for sp in specs])
    v0 = units.m_s_to_um_ns(pj.velocity_m_s)
    cfl = scn.numerics.cfl
    dev = lambda a, dtype: wp.array(a, dtype=dtype, device=device)  # noqa: E731
    membrane = cat(lambda sp: np.full(len(sp.points), sp.law == "oxide-membrane"))
    bonds = cat(lambda sp: np.full(len(sp.points), sp.law in BOND_LAWS))   # massless adhesion points
    top_row = (body == BODY_TARGET) & (x0[:, 2] > -s) & ~membrane & ~bonds  # the substrate's top layer of points
    normal0 = cat(lambda sp: sp.normal0 if sp.normal0 is not None else np.zeros((len(sp.points), 3))).astype(np.float32)
    film_t = cat(lambda sp: np.full(len(sp.points), sp.film_thickness))
    host_points = {"mass": mass, "vol0": vol0, "body": body, "material_id": mat_id, "normal0": normal0}
    points = PointArrays(n, device, MODEL_FIELDS)
    for f in MODEL_FIELDS:
        getattr(points, f.name).assign(host_points[f.name])
    model = Model(
        formulation=formulation,
        device=device,
        n_particles=n,
        n_bodies=n_bodies,
        parts=parts,
        measure=measure,
        points=points,
        materials=wp.array(mats, dtype=Material, device=device),
        material_names=[sp.material_name for sp in specs],
        grid=grid,
        node_radius=dev(node_r.astype(np.float32), float),
        bc_mask=dev(bc.ravel(), wp.int32),
        contact=contact_params(scn, has_wall),
        cfl=cfl,
        wave_speed=c,
        dt_max=scn.output.interval_ns,
        erode_failed=scn.damage.enabled and scn.damage.failed_points == "eroded",
        host={
            "geometry": geo,
            **host_points,
            "x0": x0,
            "substrate_top": top_row,
            "lattice": ~membrane & ~bonds,  # points of the bodies' lattices (not membrane film or adhesion points)
            "bond": bonds,
            "film": film_t > 0.0,   # oxide points (membrane or resolved layer)
            # the surface area each oxide point stands for [um^2] (per radian in r-z)
            "film_area": np.divide(vol0, film_t, out=np.zeros(n), where=film_t > 0.0),
            "film_thickness": film_t,
            # per point: the oxide's tensile strength [GPa] and full-opening crack strain [-]
            "film_ft": cat(lambda sp: np.full(len(sp.points), sp.material.tensile_strength if sp.is_film else 0.0)),
            "film_ec": cat(lambda sp: np.full(len(sp.points), sp.material.crack_strain if sp.is_film else 0.0)),
            "cp": np.array([0.0 if m.surface_tracer else m.cp for m in mats])[mat_id],  # heat content weights
            "T0": cat(lambda sp: np.full(len(sp.points), sp.temperature)),
            "v0": v0,
            "impact_angle_deg": pj.impact_angle_deg,
            "node_share": share,
            "memory_bytes": need,
        },
    )

    model.bonds = bond_set(scn, specs, parts, x0, film_t, vol0, h, device)
    state = State.allocate(n, device)
    state.x.assign(x0)
    vel = np.zeros((n, 3), dtype=np.float32)
    vel[:] = cat(lambda sp: np.tile(sp.velocity, (len(sp.points), 1)))
    state.v.assign(vel)
    state.F_e.assign(np.tile(np.eye(3, dtype=np.float32), (n, 1, 1)))
    state.T.assign(model.host["T0"].astype(np.float32))
    clock = Clock.allocate(cfl * h / (c + v0), device)
    return model, state, clock
