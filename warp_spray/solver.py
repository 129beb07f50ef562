"""Explicit MPM solver: one time step as a list of phases, no host sync inside.

    clear grid -> P2G -> grid update -> contact -> boundary -> work booking -> G2P
    -> constitutive update (per part, law fixed at compile time) -> clock

The solver owns its scratch (grid fields and per-point scratch, both declared in
warp_spray.fields); Model is read-only and State is double-buffered by the
caller: step(state_in, state_out) never writes state_in.

On CUDA with two deformable bodies, the contact moments (mass-weighted positions, mass
gradients) are added after P2G only where both bodies are (kernels.contact_moments): the
values contact reads are the same, and P2G does 6 of its 16 atomic adds per node fewer. On
the CPU, where an atomic add is a plain add, the extra pass costs more than it saves, and
P2G adds them everywhere as before. WARP_SPRAY_CONTACT_MOMENTS = "everywhere" or
"near-contact" (read at import) overrides the choice, for benchmarks and tests.

The 3D P2G can accumulate per block in shared memory over points binned by brick
(kernels.p2g_binned; the bins are sorted again before every P2G): the same sums in another
order, written for CUDA. It is not the default yet: no GPU has measured it (BENCHMARKS.md,
"Binned P2G"). WARP_SPRAY_P2G = "binned" (read at import) selects it, "atomic" or unset the
atomic P2G; WARP_SPRAY_P2G_BRICK (cells, default 4) sets the brick's edge.
"""

from __future__ import annotations

import os

import warp as wp

from kernels import constitutive, contact, energy, grid as grid_phase, timestep, transfer_axisym
from kernels.adhesion import make_adhesion_kernels
from kernels.contact_moments import make_contact_moments
from kernels.p2g_binned import bin_keys_3d, make_p2g_binned_3d
from kernels.slots import N_STRIPES
from kernels.transfer_3d import make_g2p_3d, make_transfer_3d
from warp_spray.fields import GRID_SCRATCH, SCRATCH_FIELDS
from warp_spray.model import Clock, Model, PointArrays, State
from warp_spray.parts import BOND_LAWS, ERODIBLE_LAWS

CONTACT_MOMENTS = os.environ.get("WARP_SPRAY_CONTACT_MOMENTS", "")
if CONTACT_MOMENTS not in ("", "everywhere", "near-contact"):
    raise ValueError(f"WARP_SPRAY_CONTACT_MOMENTS = {CONTACT_MOMENTS!r}: allowed are 'everywhere', 'near-contact' "
                     "or unset")
P2G_PATH = os.environ.get("WARP_SPRAY_P2G", "")
if P2G_PATH not in ("", "atomic", "binned"):
    raise ValueError(f"WARP_SPRAY_P2G = {P2G_PATH!r}: allowed are 'atomic', 'binned' or unset")
P2G_BRICK = int(os.environ.get("WARP_SPRAY_P2G_BRICK", "4"))
P2G_CHUNK = 256  # points per block of the binned P2G (its block_dim on CUDA)


def p2g_binned(model: Model) -> bool:
    """Whether the 3D P2G runs binned (see the module docstring); never in r-z."""
    return model.formulation != "axisymmetric" and P2G_PATH == "binned"


def moments_in_p2g(model: Model) -> bool:
    """Whether P2G adds the contact moments at every node (see the module docstring)."""
    if model.n_bodies == 1 or CONTACT_MOMENTS == "everywhere":
        return True
    if CONTACT_MOMENTS == "near-contact":
        return False
    return not wp.get_device(model.device).is_cuda


class GridFields:
    """Per-step grid scratch (warp_spray.fields.NODE_FIELDS, role "scratch"): per-body fields
    (n_bodies * n_nodes) and fields shared by the bodies (n_nodes)."""

    def __init__(self, n_nodes: int, n_bodies: int, device: str):
        for f in GRID_SCRATCH:
            setattr(self, f.name, wp.zeros((n_bodies if f.per_body else 1) * n_nodes, dtype=f.dtype, device=device))

    def clear(self) -> None:
        for f in GRID_SCRATCH:
            if f.cleared:
                getattr(self, f.name).zero_()


class Solver:
    """Advances a State by one adaptive time step; the step size lives in Clock.dt."""

    def __init__(self, model: Model, contact_moments_in_p2g: bool | None = None, binned: bool | None = None,
                 brick: int | None = None):
        self.model = model
        in_p2g = moments_in_p2g(model) if contact_moments_in_p2g is None else contact_moments_in_p2g
        if model.n_bodies == 1:
            in_p2g = True  # a rigid wall reads body 0's moments wherever it is
        axisym = model.formulation == "axisymmetric"
        mirror = (model.grid.sym_x == 1, model.grid.sym_y == 1)
        if axisym:
            self.p2g, self.g2p = transfer_axisym.make_p2g_axisym(in_p2g), transfer_axisym.g2p_axisym
        else:
            self.p2g, self.g2p = make_transfer_3d(*mirror, contact_moments=in_p2g)
        self.bins = None
        if not axisym and (p2g_binned(model) if binned is None else binned):
            self.bins = PointBins(model, *mirror, contact_moments=in_p2g, brick=brick or P2G_BRICK)
        self.moments = None if in_p2g else make_contact_moments(axisym, *mirror)
        dev = model.device
        self.grid = GridFields(model.grid.n_nodes, model.n_bodies, dev)
        self.scratch = PointArrays(model.n_particles, dev, SCRATCH_FIELDS)  # grad_v, T_mid
        self.updates = [(part, constitutive.make_update_kernel(part.law, model.erode_failed and
                                                               part.law in ERODIBLE_LAWS))
                        for part in model.parts if part.law not in BOND_LAWS]
        # The adhesion points (kernels.adhesion) are massless and come last: the transfers to the
        # grid skip them, a G2P of their own moves them (kernels.tracer), and their speed does not
        # set the step.
        self.n_grid = model.n_particles
        self.adhesion = None
        if model.bonds is not None:
            self.adhesion = make_adhesion_kernels(axisym, *mirror)
            # they move with their body's mass-weighted velocity field (kernels.tracer)
            self.g2p_tracers = transfer_axisym.make_g2p_axisym(True) if axisym else make_g2p_3d(*mirror, True)
            self.n_grid = model.bonds.first_bond
            self.g_expo = wp.zeros(model.n_bodies * model.grid.n_nodes, dtype=wp.vec2, device=dev)
            self.tracer_vmax2 = wp.zeros(N_STRIPES, dtype=float, device=dev)

    def step(self, state_in: State, state_out: State, clock: Clock) -> None:
        m, g, sc, pts = self.model, self.grid, self.scratch, self.model.points
        dev = m.device
        n = self.n_grid
        g.clear()
        self.transfer_to_grid(state_in)
        if self.moments is not None:
            wp.launch(self.moments, dim=n, device=dev, inputs=[m.grid, pts.body, pts.mass, state_in.x,
                                                               state_in.status, g.mass], outputs=[g.xm, g.gradm])
        if self.adhesion is not None:
            self._bond_forces(state_in)
        wp.launch(grid_phase.update_nodes, dim=m.grid.n_nodes, device=dev, inputs=[
            m.grid, m.n_bodies, clock.dt,
            g.mass, g.mom, g.force, g.mc, g.mcT, g.heat,
        ], outputs=[g.v0, g.vs, g.T, g.dT])
        wp.launch(contact.resolve_contact, dim=m.grid.n_nodes, device=dev, inputs=[
            m.grid, m.contact, m.node_radius, clock.dt, g.mass, g.xm, g.gradm, g.vs,
        ], outputs=[g.vc, g.jt, g.contact, clock.diag])
        wp.launch(grid_phase.apply_boundary, dim=m.n_bodies * m.grid.n_nodes, device=dev,
                  inputs=[m.grid, m.bc_mask, g.vc], outputs=[g.v])
        wp.launch(energy.book_grid_work, dim=m.grid.n_nodes, device=dev, inputs=[
            m.grid, m.n_bodies, m.contact, clock.dt, g.mass, g.force, g.v0, g.vs, g.vc, g.v, g.jt,
        ], outputs=[g.qf, clock.stripes])
        self._g2p(self.g2p, 0, n, state_in, state_out, clock.vmax2, clock)
        if self.adhesion is not None:
            self._g2p(self.g2p_tracers, n, m.n_particles, state_in, state_out, self.tracer_vmax2, clock)
        for part, kernel in self.updates:
            wp.launch(kernel, dim=part.count, device=dev, inputs=[
                m.materials, pts.material_id, pts.vol0, pts.normal0, part.first, clock.dt,
                sc.grad_v, state_in.F_e, state_in.eps_p, sc.T_mid, state_in.w_p,
                state_in.damage, state_in.crack, state_in.w_d, state_in.status, state_in.stress, state_in.psi,
            ], outputs=[
                state_out.F_e, state_out.eps_p, state_out.rate, state_out.T, state_out.stress,
                state_out.psi, state_out.w_p, state_out.damage, state_out.crack, state_out.w_d, state_out.status,
            ])
        if self.adhesion is not None:
            self._bond_update(state_in, state_out, clock)
        wp.launch_tiled(timestep.advance_clock, dim=[1], block_dim=N_STRIPES, device=dev, inputs=[
            m.cfl, m.grid.h, m.wave_speed, m.dt_max,
        ], outputs=[clock.time, clock.step, clock.dt, clock.vmax2, clock.stripes, clock.diag])

    def transfer_to_grid(self, state_in: State) -> None:
        """P2G of the grid points (binned or atomic) into the cleared grid."""
        m, g, pts = self.model, self.grid, self.model.points
        args = [
            m.grid, m.materials, pts.material_id, pts.body, pts.mass, pts.vol0,
            state_in.x, state_in.v, state_in.C, state_in.stress, state_in.F_e, state_in.T,
            state_in.grad_T, state_in.status, g.mass, g.mom, g.force, g.xm, g.gradm, g.mc, g.mcT, g.heat,
        ]
        if self.bins is not None:
            self.bins.p2g(self.n_grid, state_in.x, args)
        else:
            wp.launch(self.p2g, dim=self.n_grid, device=m.device, inputs=args)

    def _g2p(self, kernel, lo: int, hi: int, state_in: State, state_out: State, vmax2: wp.array,
             clock: Clock) -> None:
        """G2P of points lo..hi-1 (views of the per-point arrays) by kernel; their speeds go to vmax2."""
        m, g, sc, pts = self.model, self.grid, self.scratch, self.model.points
        if lo == 0 and hi == m.n_particles:
            part = lambda a: a  # noqa: E731
        else:
            part = lambda a: a[lo:hi]  # noqa: E731
        wp.launch(kernel, dim=hi - lo, device=m.device, inputs=[
            m.grid, m.materials, part(pts.material_id), part(pts.body), clock.dt, part(state_in.x), part(state_in.v),
            part(state_in.T), part(state_in.interface), part(state_in.status), g.mc, g.v, g.T, g.dT, g.qf, g.contact,
            g.mass,
        ], outputs=[
            part(state_out.x), part(state_out.v), part(state_out.C), part(sc.grad_v), part(sc.T_mid),
            part(state_out.grad_T), part(state_out.interface), part(state_out.status), vmax2, clock.health,
        ])

    def _bond_forces(self, st: State) -> None:
        """Adhesion before the momentum update: the films' exposure on the grid, the bonds'
        tractions into the internal forces (kernels.adhesion)."""
        m, g, b = self.model, self.grid, self.model.bonds
        film_exposure, bond_forces, _ = self.adhesion
        self.g_expo.zero_()
        if b.film_index.shape[0] > 0:
            wp.launch(film_exposure, dim=b.film_index.shape[0], device=m.device, inputs=[
                m.grid, b.film_index, b.film_area, m.points.body, st.x, st.crack, st.status], outputs=[self.g_expo])
        wp.launch(bond_forces, dim=b.count, device=m.device, inputs=[
            m.grid, b.params, b.first_bond, b.first_anchor, st.x, st.F_e, m.points.normal0, st.eps_p, st.crack,
            st.status, g.mass,
        ], outputs=[g.force])

    def _bond_update(self, st_in: State, st_out: State, clock: Clock) -> None:
        """Adhesion after the constitutive update: bond formation, the bonds' history and
        energies, the adhesion points' state (kernels.adhesion)."""
        m, g, b, sc = self.model, self.grid, self.model.bonds, self.scratch
        wp.launch(self.adhesion[2], dim=b.count, device=m.device, inputs=[
            m.grid, b.params, m.materials, m.points.material_id, m.points.normal0, b.area0, b.host,
            b.first_bond, b.first_anchor, clock.dt, g.mass, g.contact, self.g_expo,
            sc.grad_v, sc.T_mid, st_in.F_e, st_in.eps_p, st_in.crack, st_in.damage, st_in.w_d, st_out.status,
        ], outputs=[
            st_out.x, st_out.F_e, st_out.eps_p, st_out.rate, st_out.T, st_out.stress, st_out.psi, st_out.w_p,
            st_out.damage, st_out.crack, st_out.w_d,
        ])


class PointBins:
    """The points of the grid transfers binned by (body, brick) for the binned 3D P2G
    (kernels.p2g_binned): sorted keys and point indices, 2 x 2 int32 per point (the radix
    sort's room)."""

    def __init__(self, model: Model, mirror_x: bool, mirror_y: bool, contact_moments: bool, brick: int = 4):
        self.model = model
        self.brick = brick
        n = max(model.n_particles, 1)
        self.keys = wp.zeros(2 * n, dtype=wp.int32, device=model.device)
        self.index = wp.zeros(2 * n, dtype=wp.int32, device=model.device)
        g, b = model.grid, brick
        n_keys = model.n_bodies * (-(-g.nx // b)) * (-(-g.ny // b)) * (-(-g.nz // b))
        self.key_bits = max(1, int(n_keys - 1).bit_length())
        self.bin_keys = bin_keys_3d(b)
        self.kernel = make_p2g_binned_3d(mirror_x, mirror_y, contact_moments, brick=b, chunk=P2G_CHUNK)

    def sort(self, n: int, x: wp.array) -> None:
        """Bins of points 0..n-1 at positions x."""
        m = self.model
        wp.launch(self.bin_keys, dim=n, device=m.device, inputs=[m.grid, m.points.body, x],
                  outputs=[self.keys, self.index])
        wp.utils.radix_sort_pairs(self.keys, self.index, n, 0, self.key_bits)

    def p2g(self, n: int, x: wp.array, args: list) -> None:
        """Binned P2G of points 0..n-1 (args: p2g_3d's), the bins sorted first."""
        if n == 0:
            return
        self.sort(n, x)
        wp.launch_tiled(self.kernel, dim=[-(-n // P2G_CHUNK)], block_dim=P2G_CHUNK, device=self.model.device,
                        inputs=[n, self.keys, self.index, *args])
