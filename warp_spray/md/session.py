"""A thin driver around one LAMMPS instance: set up a TiO2 box, run in chunks (for
progress, sampling and a prompt Ctrl-C), gather frames as ase.Atoms.

Time [ps], temperature [K], pressure [GPa] at this interface; LAMMPS runs `units metal`.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from .lammps_env import is_root, new_lammps
from .potentials import Potential

GPA_PER_BAR = 1.0e-4


def progress(msg: str) -> None:
    """One progress line on stderr, from rank 0 only."""
    if is_root():
        print(msg, file=sys.stderr, flush=True)


class Session:
    """One LAMMPS instance holding a TiO2 system (atom types: the potential's `species`)."""

    def __init__(self, potential: Potential, timestep_fs: float, log_path: Path | None):
        self.potential = potential
        self.dt_ps = timestep_fs * 1.0e-3
        self.lmp = new_lammps(log_path)
        self.slab = False

    # --- setup -------------------------------------------------------------------------
    def read_data(self, data_path: Path, boundary: str = "p p p") -> None:
        self.slab = boundary.split()[2] != "p"
        self.commands([
            "units metal",
            "atom_style charge",
            f"boundary {boundary}",
            f"read_data {data_path}",
            *(f"group {el} type {t}" for t, el in enumerate(self.potential.species, start=1)),
        ])
        self.commands(self.potential.commands(slab=self.slab))
        self.commands([
            "neighbor 2.0 bin",
            "neigh_modify every 1 delay 0 check yes",
            f"timestep {self.dt_ps}",
            "thermo_style custom step time temp pe ke etotal press pxx pyy pzz lx ly lz vol density",
            "thermo_modify flush yes",
        ])

    def open_z(self, vacuum_A: float) -> None:
        """Cut the periodic box at its z boundary: z becomes non-periodic with `vacuum_A`
        of empty space split above and below (the potential is re-set for a slab)."""
        if self.lmp.has_id("fix", "qeq_comb"):
            self.command("unfix qeq_comb")
        self.commands([
            "kspace_style none",
            "set group all image NULL NULL 0",
            "change_box all boundary p p f",
            f"change_box all z delta {-0.5 * vacuum_A} {0.5 * vacuum_A} units box",
        ])
        self.slab = True
        self.commands(self.potential.commands(slab=True))

    def commands(self, cmds: list[str]) -> None:
        self.lmp.commands_list(cmds)

    def command(self, cmd: str) -> None:
        self.lmp.command(cmd)

    # --- running -----------------------------------------------------------------------
    def steps(self, duration_ps: float) -> int:
        return max(1, round(duration_ps / self.dt_ps))

    def run(self, duration_ps: float, chunk_ps: float, label: str,
            sample: Callable[[float], bool | None] | None = None, thermo_every_ps: float = 1.0) -> float:
        """Run `duration_ps` as one logical LAMMPS run (ramps and fix deform span all of it)
        in chunks of `chunk_ps`; `sample(t_ps)` is called after each chunk, t from 0, and
        ends the run early by returning True. Returns the time run [ps].

        A chunk that ends short (LAMMPS' `timer timeout` stopped it) ends the run too: its
        last step is no thermo step, so no keyword that needs a compute (temp, press) is
        read after it; `sample` is still called, with the time actually run."""
        total = self.steps(duration_ps)
        chunk = max(1, min(total, self.steps(chunk_ps)))
        start = int(self.lmp.get_thermo("step"))
        stop = start + total
        self.command(f"thermo {max(1, self.steps(thermo_every_ps))}")
        done, last_report, t0 = 0, -1, time.perf_counter()
        while done < total:
            n = min(chunk, total - done)
            self.command(f"run {n} start {start} stop {stop} pre {'yes' if done == 0 else 'no'} post no")
            planned, done = done + n, int(self.lmp.get_thermo("step")) - start
            stop_now = bool(sample(done * self.dt_ps)) if sample is not None else False
            if done < planned:
                progress(f"  {label}: stopped by the wall-time limit at {done * self.dt_ps:.2f} ps")
                break
            tenth = int(10 * done / total)
            if tenth != last_report:
                last_report = tenth
                el = time.perf_counter() - t0
                progress(f"  {label}: {done * self.dt_ps:7.2f}/{duration_ps:.2f} ps  "
                         f"T={self.thermo('temp'):7.1f} K  P={self.pressure_GPa():7.3f} GPa  "
                         f"rho={self.thermo('density'):.3f} g/cm3  ({el:.0f} s)")
            if stop_now:
                progress(f"  {label}: stopped at {done * self.dt_ps:.2f} ps")
                break
        return done * self.dt_ps

    def minimize(self, etol: float = 1e-8, ftol: float = 1e-8, maxiter: int = 2000) -> None:
        self.commands(["min_style cg", f"minimize {etol} {ftol} {maxiter} {10 * maxiter}"])

    # --- reading -----------------------------------------------------------------------
    def thermo(self, keyword: str) -> float:
        return float(self.lmp.get_thermo(keyword))

    def pressure_GPa(self) -> float:
        return self.thermo("press") * GPA_PER_BAR

    def natoms(self) -> int:
        return int(self.lmp.get_natoms())

    def frame(self):
        """Current configuration as ase.Atoms (ordered by atom id, positions wrapped)."""
        from ase import Atoms

        n = self.natoms()
        x = np.ctypeslib.as_array(self.lmp.gather_atoms("x", 1, 3)).reshape(n, 3).copy()
        types = np.ctypeslib.as_array(self.lmp.gather_atoms("type", 0, 1)).copy()
        q = np.ctypeslib.as_array(self.lmp.gather_atoms("q", 1, 1)).copy()
        boxlo, boxhi, xy, yz, xz, periodicity, _ = self.lmp.extract_box()
        lengths = np.array(boxhi) - np.array(boxlo)
        cell = np.array([[lengths[0], 0, 0], [xy, lengths[1], 0], [xz, yz, lengths[2]]])
        species = self.potential.species
        atoms = Atoms(symbols=[species[t - 1] for t in types], positions=x - np.array(boxlo),
                      cell=cell, pbc=[bool(p) for p in periodicity])
        atoms.set_initial_charges(q)
        atoms.wrap()
        return atoms

    def write_data(self, path: Path) -> None:
        """LAMMPS data file (LAMMPS writes it from rank 0)."""
        self.command(f"write_data {path} nocoeff")

    def close(self) -> None:
        self.lmp.close()
