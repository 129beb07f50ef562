"""The one-screen summary printed after a run."""

from __future__ import annotations

ROWS = [
    ("crater diameter (mouth)", "crater_diameter_um", "um", "{:.2f}"),
    ("crater ratio (mouth / particle diameter)", "crater_ratio", "", "{:.3f}"),
    ("crater diameter at half depth / rim crest", ("crater_half_depth_diameter_um", "crater_rim_diameter_um"),
     "um", "{:.2f}"),
    ("largest contact diameter", "contact_diameter_max_um", "um", "{:.2f}"),
    ("flattening ratio (splat / particle diameter)", "flattening_ratio", "", "{:.3f}"),
    ("splat height ratio", "splat_height_ratio", "", "{:.3f}"),
    ("impact-face diameter (rod)", "impact_face_diameter_um", "um", "{:.2f}"),
    ("detached particle mass", "detached_mass_fraction", "", "{:.4f}"),
    ("penetration depth", "penetration_depth_um", "um", "{:.2f}"),
    ("contact radius (end / max)", ("contact_radius_um", "contact_radius_max_um"), "um", "{:.2f}"),
    ("peak interface temperature", "peak_interface_temperature_K", "K", "{:.0f}"),
    ("  reached at", "peak_interface_temperature_time_ns", "ns", "{:.2f}"),
    ("peak interface band temperature", "peak_interface_band_temperature_K", "K", "{:.0f}"),
    ("film intact: particle / substrate", ("film_intact_fraction_particle", "film_intact_fraction_substrate"),
     "", "{:.3f}"),
    ("film broken: particle / substrate", ("film_broken_fraction_particle", "film_broken_fraction_substrate"),
     "", "{:.3f}"),
    ("film intact: particle", "film_intact_fraction_particle", "", "{:.3f}"),
    ("film intact: substrate", "film_intact_fraction_substrate", "", "{:.3f}"),
    ("residual oxide radius", "residual_oxide_radius_um", "um", "{:.2f}"),
    ("clean metal contact area", "clean_contact_area_um2", "um^2", "{:.1f}"),
    ("clean metal contact fraction", "clean_contact_fraction", "", "{:.3f}"),
    ("expelled oxide (fraction of interface film)", "expelled_oxide_fraction", "", "{:.3f}"),
    ("metal-metal contact through the gaps (fraction)", "metal_contact_fraction", "", "{:.3f}"),
    ("failed points (damage)", "failed_points", "", "{:.0f}"),
    ("ejected particle mass (left the grid)", "ejected_mass_fraction_particle", "", "{:.4f}"),
    ("eroded particle mass (failed, removed)", "eroded_mass_fraction_particle", "", "{:.4f}"),
    ("substrate mass ejected / eroded", ("ejected_mass_substrate_ng", "eroded_mass_substrate_ng"), "ng", "{:.4f}"),
    ("deposit balance (particle kept - substrate removed)", "deposit_balance", "", "{:.4f}"),
    ("max temperature anywhere", "max_temperature_K", "K", "{:.0f}"),
    ("max equivalent plastic strain", "max_eps_p", "", "{:.2f}"),
    ("peak contact force", "peak_contact_force_N", "N", "{:.3f}"),
    ("rebound velocity (+ = away)", "rebound_velocity_m_s", "m/s", "{:.1f}"),
    # off-normal impacts (warp_spray.measure.asymmetry; only "oblique" models have them)
    ("crater length / width (along / across)", ("crater_length_um", "crater_width_um"), "um", "{:.2f}"),
    ("splat length / width (along / across)", ("splat_length_um", "splat_width_um"), "um", "{:.2f}"),
    ("downstream shift: splat / crater", ("splat_shift_um", "crater_shift_um"), "um", "{:.2f}"),
    ("contact area (footprint)", "contact_area_um2", "um^2", "{:.1f}"),
    ("particle velocity: tangential / normal", ("particle_tangential_velocity_m_s", "particle_normal_velocity_m_s"),
     "m/s", "{:.1f}"),
    ("particle spin (+ = topspin)", "particle_spin_rad_us", "rad/us", "{:.3f}"),
    ("interface temperature mean: leading / trailing",
     ("interface_temperature_mean_leading_K", "interface_temperature_mean_trailing_K"), "K", "{:.0f}"),
    ("particle film intact: leading / trailing",
     ("film_intact_fraction_particle_leading", "film_intact_fraction_particle_trailing"), "", "{:.3f}"),
    ("metal contact: leading / trailing", ("metal_contact_fraction_leading", "metal_contact_fraction_trailing"),
     "", "{:.3f}"),
    ("outcome", "outcome", "", "{}"),
    ("  decided at", "outcome_time_ns", "ns", "{:.2f}"),
    ("bonded area (largest / end)", ("bonded_area_max_um2", "bonded_area_um2"), "um^2", "{:.1f}"),
    ("bonded fraction of the largest contact area", "bonded_fraction_of_contact", "", "{:.3f}"),
    ("largest bond traction", "bond_traction_peak_GPa", "GPa", "{:.3f}"),
    ("fracture energy the bonds need to hold it", "fracture_energy_to_hold_J_m2", "J/m^2", "{:.0f}"),
]
ROD_ONLY = ("impact_face_diameter_um",)  # measured for every projectile, shown for rods
DAMAGE_ONLY = ("failed_points", "damage_dissipation_nJ")  # always 0 with [damage] off: not shown then
# points out of the continuum (kernels.point_status): shown when there are any
REMOVED = ("ejected_mass_fraction_particle", "eroded_mass_fraction_particle", "ejected_mass_substrate_ng",
           "eroded_mass_substrate_ng")
ENERGY = [
    ("kinetic", "kinetic_energy_nJ"), ("elastic (stored)", "elastic_energy_nJ"),
    ("plastic work", "plastic_work_nJ"), ("friction work", "friction_work_nJ"),
    ("contact (normal impulses)", "contact_dissipation_nJ"), ("boundary constraints", "boundary_work_nJ"),
    ("transfer (numerical)", "transfer_dissipation_nJ"),
    ("damage (metals)", "damage_dissipation_nJ"), ("film fracture", "film_fracture_energy_nJ"),
    ("film crushing", "film_crushing_energy_nJ"),
    ("adhesion (bond fracture)", "adhesion_work_nJ"),
]


# Units of the summary entries that are not the final value of a series (those have the
# series' unit, measure.SERIES_UNITS); "1" dimensionless, "" text.
SUMMARY_UNITS = {
    "peak_interface_temperature_K": "K", "peak_interface_temperature_time_ns": "ns",
    "contact_radius_max_um": "um", "contact_diameter_max_um": "um", "peak_interface_band_temperature_K": "K",
    "peak_contact_force_N": "N", "initial_kinetic_energy_nJ": "nJ",
    "end_time_ns": "ns", "steps": "1", "n_particles": "1", "wall_time_s": "s", "device": "",
    "outcome": "", "outcome_code": "1", "outcome_time_ns": "ns", "bonded_area_max_um2": "um^2",
    "bonded_fraction_of_contact": "1", "bonded_fraction_end": "1", "bond_traction_peak_GPa": "GPa",
    "fracture_energy_to_hold_J_m2": "J/m^2",
}


def summary_units(summary: dict, series_units: dict[str, str]) -> dict[str, str]:
    """name -> unit for every summary entry (written as /summary's units attribute). An entry
    in neither table gets "" rather than stopping a finished run; a test keeps the tables
    complete."""
    return {k: SUMMARY_UNITS.get(k, series_units.get(k, "")) for k in summary}


def _fmt(fmt: str, v) -> str:
    """fmt.format(v) without a negative zero ("-0.00" is 0.00 at the precision shown)."""
    text = fmt.format(v)
    if "-" not in text or any(c in "123456789" for c in text):
        return text
    padded = text.replace("-", " ", 1)  # keep a padded field's width
    return padded if text[0] == " " else padded.lstrip()


# A sound run closes its energy books to well under this (the default impact to 1e-4, every test
# case within it: the bound the tests assert, docs/bonding.md, issue 18): beyond it a result is
# numerically suspect, whatever else it says.
BOOKS_TOLERANCE = 0.02


def books_warning(energy_error: float) -> str | None:
    """A warning when the energy books do not close within BOOKS_TOLERANCE of E0, else None."""
    if abs(energy_error) <= BOOKS_TOLERANCE:
        return None
    return (f"the energy books do not close: {100 * abs(energy_error):.1f} % of the initial kinetic energy is "
            f"unaccounted for (a sound run: under {100 * BOOKS_TOLERANCE:g} %); the result is numerically suspect")


def melt_warning(scn, s: dict) -> str | None:
    """A warning when some point reached the lower melting temperature of the two bodies, else
    None. The model has no melting: no latent heat, and the bilinear Johnson-Cook flow stress
    (study eq. 1-2) is zero at and above T_melt, so such material is a strengthless solid, not
    a melt (seen at oblique impacts on the d_p/50 grid, docs/angle.md)."""
    bodies = [m for m in (scn.projectile.material, getattr(scn.target, "material", None)) if m is not None]
    t_max = s.get("max_temperature_K")
    if t_max is None or not bodies:
        return None
    first = min(bodies, key=lambda m: m.melt_temperature_K)
    if t_max < first.melt_temperature_K:
        return None
    return (f"the temperature reached {t_max:.0f} K, at or above {first.name}'s melting temperature "
            f"({first.melt_temperature_K:.0f} K): the model has no melting (no latent heat, zero strength "
            "above it), so that material is outside what it represents")


def bound_words(scn) -> str:
    """Says so when the outcome is the formation-limited bound's, not the model's prediction."""
    if scn.adhesion.enabled and scn.adhesion.separation_law == "unbreakable":
        return ", bonds unbreakable (the formation-limited bound: docs/bonding.md)"
    return ""


def format_summary(scn, res) -> str:
    s = res.summary
    lines = [f"== {scn.name}: {scn.projectile.material.name} d = {scn.projectile.diameter_um:g} um "
             f"at {scn.projectile.velocity_m_s:g} m/s, {scn.numerics.geometry}, "
             f"{scn.cells_across_diameter():g} cells/diameter{bound_words(scn)} =="]
    rows = ROWS if scn.projectile.shape == "cylinder" else [r for r in ROWS if r[1] not in ROD_ONLY]
    hidden = () if scn.damage.enabled else DAMAGE_ONLY
    if not any(s.get(k, 0.0) for k in REMOVED):
        hidden += (*REMOVED, "deposit_balance")
    shown: set[str] = set()
    table = []
    for label, key, unit, fmt in rows:
        keys = key if isinstance(key, tuple) else (key,)
        if not all(k in s for k in keys) or shown.issuperset(keys) or set(keys) & set(hidden):
            continue
        shown.update(keys)
        table.append((label, " / ".join(_fmt(fmt, s[k]) for k in keys), unit))
    width = max((len(label) for label, _, _ in table), default=0)
    lines += [f"  {label:<{width}} {val} {unit}".rstrip() for label, val, unit in table]
    e0 = s["initial_kinetic_energy_nJ"]
    lines.append(f"  energy balance at t = {s['end_time_ns']:.2f} ns (initial kinetic {e0:.1f} nJ = 100 %):")
    for label, key in ENERGY:
        if key not in s or key in hidden:
            continue
        lines.append(f"    {label:<24} {_fmt('{:12.2f}', s[key])} nJ  {_fmt('{:6.2f}', 100 * s[key] / e0)} %")
    lines.append(f"    {'heat content rise':<24} {s['heat_nJ']:12.2f} nJ  {100 * s['heat_nJ'] / e0:6.2f} %  (part of the above)")
    gone = s.get("removed_kinetic_energy_nJ", 0.0) + s.get("removed_internal_energy_nJ", 0.0)
    if gone:
        lines.append(f"    {'ejected + eroded points':<24} {gone:12.2f} nJ  {100 * gone / e0:6.2f} %  (kinetic + internal: "
                     "part of the above)")
    lines.append(f"    {'unaccounted (time int.)':<24} {'':>12}     {100 * s['energy_error']:6.2f} %")
    for warning in (books_warning(s["energy_error"]), melt_warning(scn, s)):
        if warning:
            lines.append(f"  warning: {warning}")
    lines.append(f"  {s['n_particles']} material points, {s['steps']} steps, {s['wall_time_s']:.1f} s wall on {s['device']}")
    if res.result_path:
        lines.append(f"  result: {res.result_path}")
    if res.rrd_path:
        lines.append(f"  recording: {res.rrd_path}  (view: rerun {res.rrd_path})")
    return "\n".join(lines)
