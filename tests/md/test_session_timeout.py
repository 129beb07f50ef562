"""Session.run when LAMMPS' `timer timeout` ends a chunk early (the wall-time limit of
`oxide-rates pull --wall-limit-s`): the run stops there, reports the time actually run, and
reads no thermo keyword that needs a compute after the short chunk. LAMMPS itself raises
"Compute used in variable thermo keyword between runs is not current" for such a read (seen
on the 16-core device on 2026-12-21, a 1e8 /s pull 175 ps into 220); the stand-in below raises
the same way, so this runs without LAMMPS."""

import re

import pytest

from warp_spray.md.session import Session


class TimedLammps:
    """What Session.run uses of a lammps handle: `run N` advances N steps, or only up to
    iteration `every` once the wall-time budget (counted in steps here) is spent, as
    `timer timeout ... every` does; compute-based thermo keywords are current only at the
    end of a full chunk."""

    def __init__(self, budget_steps: int, every: int):
        self.step, self.budget, self.every, self.current = 0, budget_steps, every, True

    def command(self, cmd: str) -> None:
        m = re.match(r"run (\d+) ", cmd)
        if not m:
            return
        n = int(m.group(1))
        if self.step + n > self.budget:
            n = min(n, self.every)       # the timer stops the run at its check
            self.current = False
        self.step += n

    def get_thermo(self, keyword: str) -> float:
        if keyword == "step":
            return float(self.step)
        if not self.current:
            raise RuntimeError("Compute used in variable thermo keyword between runs is not current")
        return 1.0


def _session(lmp) -> Session:
    s = object.__new__(Session)   # no LAMMPS: only what run() touches
    s.lmp, s.dt_ps = lmp, 0.001
    return s


@pytest.mark.parametrize("budget", [0, 3999, 4000, 8500, 9999])
def test_a_chunk_cut_short_by_the_timer_ends_the_run_without_stale_reads(budget, capsys):
    lmp = TimedLammps(budget_steps=budget, every=500)
    seen = []
    t = _session(lmp).run(10.0, 1.0, "[pull] tension", sample=lambda t: seen.append(t) and False)
    full = budget // 1000 * 1000                          # the chunks that ran to their end
    assert lmp.step == full + 500                         # then one cut at the timer's check
    assert t == pytest.approx(lmp.step * 0.001) and seen[-1] == pytest.approx(t)
    assert seen == pytest.approx([0.001 * s for s in range(1000, full + 1, 1000)] + [t])
    assert f"stopped by the wall-time limit at {t:.2f} ps" in capsys.readouterr().err


def test_without_a_limit_the_run_is_whole_and_reports_every_tenth(capsys):
    lmp = TimedLammps(budget_steps=10**9, every=500)
    assert _session(lmp).run(10.0, 1.0, "[pull] tension") == pytest.approx(10.0)
    err = capsys.readouterr().err
    assert lmp.step == 10000 and err.count("/10.00 ps") == 10 and "wall-time" not in err
