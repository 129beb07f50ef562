"""The printed summary (issue 22, item 7): every number with its unit, no rows that cannot
be other than zero (damage off), no negative zero, one column for all values; a bound's run
(adhesion.separation_law = "unbreakable") says so in its header."""

from types import SimpleNamespace

from warp_spray.summary import format_summary


def _print(summary, damage=False, separation_law="bilinear", target_melt_K=None):
    target = SimpleNamespace(material=None if target_melt_K is None else
                             SimpleNamespace(name="Ti-6Al-4V", melt_temperature_K=target_melt_K))
    scn = SimpleNamespace(name="t", projectile=SimpleNamespace(material=SimpleNamespace(name="CP-Ti",
                                                                                        melt_temperature_K=1933.0),
                                                               diameter_um=30.0, velocity_m_s=900.0, shape="sphere"),
                          target=target,
                          numerics=SimpleNamespace(geometry="axisymmetric"), cells_across_diameter=lambda: 12.0,
                          damage=SimpleNamespace(enabled=damage),
                          adhesion=SimpleNamespace(enabled=True, separation_law=separation_law))
    base = {"initial_kinetic_energy_nJ": 100.0, "end_time_ns": 20.0, "heat_nJ": 1.0, "energy_error": 0.0,
            "n_particles": 10, "steps": 5, "wall_time_s": 1.0, "device": "cpu", "kinetic_energy_nJ": 50.0}
    res = SimpleNamespace(summary={**base, **summary}, result_path=None, rrd_path=None)
    return format_summary(scn, res).splitlines()


SAMPLE = {"clean_contact_area_um2": 962.113, "clean_contact_fraction": 0.871, "failed_points": 0,
          "damage_dissipation_nJ": 0.0, "film_crushing_energy_nJ": -0.001, "metal_contact_fraction": 0.129,
          "crater_diameter_um": 31.78, "boundary_work_nJ": -0.0004}


def test_clean_contact_area_has_its_unit():
    lines = _print(SAMPLE)
    area = next(x for x in lines if "clean metal contact area" in x)
    assert area.split()[-2:] == ["962.1", "um^2"]
    assert any("clean metal contact fraction" in x and x.rstrip().endswith("0.871") for x in lines)


def test_damage_rows_only_with_damage_on():
    off = "\n".join(_print(SAMPLE))
    assert "failed points" not in off and "damage (metals)" not in off
    on = "\n".join(_print(SAMPLE, damage=True))
    assert "failed points (damage)" in on and "damage (metals)" in on


def test_no_negative_zero():
    text = "\n".join(_print(SAMPLE))
    assert "-0.00" not in text
    crush = next(x for x in text.splitlines() if "film crushing" in x)
    assert "0.00 nJ" in crush


def test_values_share_one_column():
    """The longest label (metal-metal contact through the gaps (fraction)) used to push its
    value one column right of the others."""
    import re

    rows = [x for x in _print(SAMPLE)[1:] if x.startswith("  ") and not x.startswith("    ")
            and "energy balance" not in x and "material points" not in x]
    cols = {re.search(r"(?<= )[-\d]", x).start() for x in rows}
    assert len(rows) >= 4 and len(cols) == 1, rows


def test_a_bound_says_so_in_its_header():
    """The formation-limited bound's outcome is not the model's prediction: its header says the
    bonds are unbreakable; the model's own (bilinear) does not."""
    assert "bonds unbreakable (the formation-limited bound" in _print(SAMPLE, separation_law="unbreakable")[0]
    assert "unbreakable" not in _print(SAMPLE)[0]


def test_books_that_do_not_close_are_a_warning():
    """A run whose energy books leave more than 2 % of E0 unaccounted (the 630 m/s probe of
    2026-12-18 before the tracers' fix: -5.35 %) says so under its balance; one that closes
    (2 % exactly is still within) says nothing."""
    sound = _print({"energy_error": -0.02})
    suspect = _print({"energy_error": -0.0535})
    assert not any("warning" in x for x in sound)
    warning = [x for x in suspect if x.startswith("  warning:")]
    assert len(warning) == 1 and "5.3 % of the initial kinetic energy is unaccounted" in warning[0]
    assert "numerically suspect" in warning[0]


def test_a_temperature_at_the_melting_point_is_a_warning():
    """The model has no melting: a run whose hottest point reached the lower T_melt of the two
    bodies says so (CP-Ti at 45 deg, d_p/50: 1959 K against 1933 K); below it, or with no
    temperature in the summary, nothing is said."""
    assert not any("melting" in x for x in _print({"max_temperature_K": 1932.0}))
    assert not any("melting" in x for x in _print({}))
    hot = [x for x in _print({"max_temperature_K": 1959.4}) if x.startswith("  warning:")]
    assert len(hot) == 1 and "1959 K" in hot[0] and "CP-Ti's melting temperature (1933 K)" in hot[0]
    lower = [x for x in _print({"max_temperature_K": 1900.0}, target_melt_K=1850.0) if "melting" in x]
    assert len(lower) == 1 and "Ti-6Al-4V's melting temperature (1850 K)" in lower[0]
