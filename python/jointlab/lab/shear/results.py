"""The end of a direct shear run: summary.json, cracks, the last snapshots, figures, report."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from jointlab.lab.cracks import crack_summary
from jointlab.lab.shear.config import SHEAR_BAND_DIAMETERS
from jointlab.results import plots
from jointlab.results.report import write_report
from jointlab.theory.barton import barton_peak_shear_strength
from jointlab.theory.patton import patton_peak_shear_strength

# The residual strength is the mean shear stress over the last tenth of the displacement.
RESIDUAL_FRACTION = 0.1
# The peak dilation angle is the least-squares slope of normal against shear displacement over
# the samples before the peak (the peak's included) within this fraction of the run's shear
# displacement, and at most the second half of the pre-peak branch (so a peak reached early
# is not read off the elastic closure); at least DILATION_MIN_SAMPLES samples. A two-point
# difference is noise, and a window past the peak reads the post-peak drop of a saw-tooth
# climbing off its asperity (a -16.6 deg "dilation" where the joint climbed at +4 deg).
DILATION_WINDOW = 0.05
DILATION_MIN_SAMPLES = 5


def peak_dilation_window(u: np.ndarray, k: int) -> np.ndarray:
    """Indices of the samples the peak dilation angle is fitted over (see DILATION_WINDOW)."""
    length = min(DILATION_WINDOW * float(u[-1]), 0.5 * float(u[k]))
    sel = np.flatnonzero((u >= u[k] - length) & (np.arange(len(u)) <= k))
    if sel.size < DILATION_MIN_SAMPLES:
        sel = np.arange(max(0, k + 1 - DILATION_MIN_SAMPLES), k + 1)
    return sel


def peak_dilation_angle_deg(u: np.ndarray, dn: np.ndarray, k: int) -> float:
    """atan of d(delta_n)/d(u) before the peak at sample ``k``, degrees (dilation positive);
    NaN when fewer than two distinct displacements precede it."""
    sel = peak_dilation_window(u, k)
    if sel.size < 2 or np.ptp(u[sel]) == 0:
        return math.nan
    slope = np.polyfit(u[sel], dn[sel], 1)[0]
    return math.degrees(math.atan(slope))


def measured_inertial_number(cfg, h: pd.DataFrame) -> float:
    """I = v sqrt(rho / sigma_n) / SHEAR_BAND_DIAMETERS (as ShearConfig.inertial_number) with
    the measured shear velocity (least-squares slope of displacement against time) and the mean
    applied normal stress over the shearing, instead of the set velocity and sigma_n0."""
    t = h["time_s"].to_numpy()
    u = h["shear_displacement_m"].to_numpy()
    sn = float(h["normal_stress_pa"].mean())
    if len(t) < 2 or np.ptp(t) == 0 or not sn > 0:
        return math.nan
    v = float(np.polyfit(t, u, 1)[0])
    return v * math.sqrt(cfg.specimen.density / sn) / SHEAR_BAND_DIAMETERS


def theory_inputs(cfg) -> dict[str, float | None]:
    """JRC, JCS, phi_b (deg) and Patton's i (deg) for the comparison, from [theory] or the
    joint's own definition."""
    t, p, law = cfg.theory, cfg.joint.profile, cfg.joint.law
    jrc = t.jrc if t.jrc is not None else (p.jrc if p.kind == "jrc" else None)
    phi_b = math.degrees(t.phi_b) if t.phi_b is not None else math.degrees(math.atan(law.sj_fric))
    if t.asperity_angle is not None:
        i = math.degrees(t.asperity_angle)
    elif p.kind == "sawtooth":
        i = math.degrees(p.angle)
    elif p.kind == "planar" and not p.angle:
        i = 0.0
    else:
        i = None
    return {"jrc": jrc, "jcs": t.jcs, "phi_b_deg": phi_b, "i_deg": i}


def criteria(th: dict, normal_stress: float) -> dict[str, float | None]:
    """Barton's (JRC-JCS) and Patton's peak shear strengths at ``normal_stress`` (Pa); None
    where the joint does not give what the criterion needs."""
    barton = patton = None
    if th["jrc"] is not None and th["jcs"] is not None:
        barton = float(
            barton_peak_shear_strength(
                normal_stress, jrc=th["jrc"], jcs=th["jcs"], phi_b_deg=th["phi_b_deg"]
            )
        )
    if th["i_deg"] is not None:
        patton = float(
            patton_peak_shear_strength(normal_stress, phi_b_deg=th["phi_b_deg"], i_deg=th["i_deg"])
        )
    return {"barton": barton, "patton": patton}


def _percent(measured: float, theory: float | None) -> float | None:
    """(measured - theory) / theory in percent: positive when the model is stronger."""
    return None if theory is None or theory == 0 else 100.0 * (measured - theory) / theory


def summarize(cfg, h: pd.DataFrame, state: dict, world) -> dict:
    u = h["shear_displacement_m"].to_numpy()
    tau = h["shear_stress_pa"].to_numpy()
    sn = h["normal_stress_pa"].to_numpy()
    target = h["normal_stress_target_pa"].to_numpy()
    dn = h["normal_displacement_m"].to_numpy()
    k = int(np.argmax(tau))
    tail = u >= (1.0 - RESIDUAL_FRACTION) * u[-1]
    s0 = float(cfg.normal.stress)
    swept = float(np.ptp(target))
    span = swept if cfg.normal.k_cns and swept > 0 else s0
    th = theory_inputs(cfg)
    # The criteria at the normal stress the joint carried at its peak (under CNS it is not
    # sigma_n0), with their values at sigma_n0 beside.
    at_peak, at_s0 = criteria(th, float(sn[k])), criteria(th, s0)
    residual, residual_sn = float(tau[tail].mean()), float(sn[tail].mean())
    # Worn smooth, both criteria come down to the basic friction: JRC log10(JCS / sigma_n) and
    # Patton's i go to 0, leaving sigma_n tan(phi_b) (phi_r = phi_b, as the Barton curve here).
    basic = residual_sn * math.tan(math.radians(th["phi_b_deg"]))
    spec = state["specimen"]
    wall = state["wall_seconds"]
    cracks = crack_summary(world)
    dilation = peak_dilation_window(u, k)
    return {
        "test": "direct shear",
        "boundary_condition": "CNS" if cfg.normal.k_cns is not None else "CNL",
        # Which closure mode the joint ran in: the default depends on how it was made.
        "joint_closure": cfg.joint.law.sj_closure,
        # Whether new joint contacts took the joint's mobilisation (sj_shear_start).
        "joint_shear_start": cfg.joint.law.sj_shear_start,
        # The joint's section factor (1 with PFC's sections, sj_sections = "disc").
        "joint_section_scale": state["joint_section_scale"],
        "normal_stress_set_pa": s0,
        "k_cns_pa_per_m": cfg.normal.k_cns,
        "peak_shear_stress_pa": float(tau[k]),
        "shear_displacement_at_peak_m": float(u[k]),
        "normal_stress_at_peak_pa": float(sn[k]),
        # The largest shear stress was the last sample: the run stopped before the peak, and
        # the "peak" is only a lower bound of the joint's strength.
        "peak_at_end": k == len(u) - 1,
        "residual_shear_stress_pa": residual,
        "residual_normal_stress_pa": residual_sn,
        "peak_dilation_angle_deg": peak_dilation_angle_deg(u, dn, k),
        "peak_dilation_window_start_m": float(u[dilation[0]]),
        "max_normal_displacement_m": float(dn.max()),
        "final_normal_displacement_m": float(dn[-1]),
        # How well the servo held: the largest |applied - target| over the shearing, as a
        # fraction of sigma_n0 (CNL) or of the range the target swept (CNS).
        "normal_stress_max_error_fraction": float(np.max(np.abs(sn - target)) / span),
        "barton_peak_shear_stress_pa": at_peak["barton"],
        "barton_difference_percent": _percent(float(tau[k]), at_peak["barton"]),
        "barton_peak_shear_stress_at_sigma_n0_pa": at_s0["barton"],
        "patton_peak_shear_stress_pa": at_peak["patton"],
        "patton_difference_percent": _percent(float(tau[k]), at_peak["patton"]),
        "patton_peak_shear_stress_at_sigma_n0_pa": at_s0["patton"],
        "basic_friction_shear_stress_pa": basic,
        "residual_difference_percent": _percent(residual, basic),
        "jrc": th["jrc"],
        "jcs_pa": th["jcs"],
        "phi_b_deg": th["phi_b_deg"],
        "asperity_angle_deg": th["i_deg"],
        **cracks,
        # The bonds the joint cut when the specimen was made: neither bonds nor cracks.
        "bonds_cut_by_joint": world.bond_counts()[1] - cracks["bonds"],
        "inertial_number": measured_inertial_number(cfg, h),
        "inertial_number_set": cfg.inertial_number(),
        "shear_velocity_m_per_s": cfg.velocity(),
        "shear_displacement_m": float(u[-1]),
        "stop_reason": state["stop_reason"],
        "particles": spec["particles"],
        # Disc centres outside the box at the end (history.csv has it at every sample).
        "particles_lost": int(h["particles_lost"].iloc[-1]),
        "porosity": spec["porosity"],
        "radius_min_m": spec["radius_min_m"],
        "radius_max_m": spec["radius_max_m"],
        "joint_length_m": state["joint_length_m"],
        "consolidation_steps": state["consolidation_steps"],
        "steps": int(state["steps"]),
        "wall_seconds": wall,
        "generation_seconds": spec["seconds"],
        "shearing_seconds": state["shear_seconds"],
        # Share of the shearing stage spent inside World.cycle (the rest: sampling in Python).
        "engine_fraction": (
            state["engine_seconds"] / state["shear_seconds"] if state["shear_seconds"] else 1.0
        ),
    }


def _mpa(value: float | None) -> str:
    return "n/a" if value is None else f"{value / 1e6:.4g} MPa"


def _against(criterion: float | None, difference: float | None, missing: str) -> str:
    if criterion is None:
        return f"n/a ({missing})"
    return f"{_mpa(criterion)}; measured {difference:+.1f}%"


def headline(summary: dict) -> list[dict[str, str]]:
    """The report's first lines: peak and residual against Barton and Patton, at the normal
    stress the joint carried, with the sign convention."""
    s = summary
    return [
        {
            "label": "Peak shear stress",
            "text": f"{_mpa(s['peak_shear_stress_pa'])} at "
            f"{s['shear_displacement_at_peak_m'] * 1e3:.4g} mm, under sigma_n = "
            f"{_mpa(s['normal_stress_at_peak_pa'])} (sigma_n0 = {_mpa(s['normal_stress_set_pa'])},"
            f" {s['boundary_condition']})",
        },
        {
            "label": "Barton (JRC-JCS) at that sigma_n",
            "text": _against(
                s["barton_peak_shear_stress_pa"],
                s["barton_difference_percent"],
                "needs theory.jrc and theory.jcs",
            ),
        },
        {
            "label": "Patton at that sigma_n",
            "text": _against(
                s["patton_peak_shear_stress_pa"],
                s["patton_difference_percent"],
                "needs a saw-tooth, a level planar joint or theory.asperity_angle",
            ),
        },
        {
            "label": "Residual shear stress",
            "text": f"{_mpa(s['residual_shear_stress_pa'])} under sigma_n = "
            f"{_mpa(s['residual_normal_stress_pa'])} (mean over the last "
            f"{RESIDUAL_FRACTION:.0%} of the shear displacement)",
        },
        {
            "label": "Residual against sigma_n tan(phi_b)",
            "text": _against(
                s["basic_friction_shear_stress_pa"], s["residual_difference_percent"], ""
            )
            + f" (Barton and Patton worn smooth, phi_b = {s['phi_b_deg']:.3g} deg)",
        },
        {
            "label": "Sign convention",
            "text": "measured % = (measured - criterion) / criterion: positive when the model is "
            "stronger than the criterion; stresses compression positive, normal displacement "
            "dilation positive",
        },
    ]


def cautions(summary: dict) -> list[str]:
    """What the headline's numbers must be read with."""
    out = []
    if summary["peak_at_end"]:
        out.append(
            "The largest shear stress is the last sample: the run stopped before the joint "
            "reached its peak, so the peak shear stress is only a lower bound (shear further)."
        )
    return out


def figures(
    run, cfg, h: pd.DataFrame, summary: dict, world, peak_world, polyline, box=None
) -> list:
    """The run's figures, as (caption, file) in the report's order: the history's curves,
    then the force chains at the peak, the crack map and the profile; the pictures of the
    specimen show the box (``box``), whatever left it."""
    figs = _history_figures(run, h, summary)
    bounds = None
    if box is not None:
        right = box.width + max(float(h["shear_displacement_m"].max()), 0.0)
        bounds = ((0.0, 0.0), (right, box.top_y))
    if peak_world is not None:
        plots.world_force_chains(
            run.path("force_chains_peak.png"),
            peak_world,
            title="contact forces at the peak",
            bounds=bounds,
        )
        figs.append(("Contact forces at the peak shear stress", "force_chains_peak.png"))
    plots.crack_map(
        run.path("crack_map.png"),
        world.positions,
        world.radii,
        world.cracks(),
        walls=world.wall_segments,
        bounds=bounds,
    )
    figs.append(("Cracks at the end, coloured by mode", "crack_map.png"))
    plots.profile(run.path("profile.png"), polyline[:, 0], polyline[:, 1], label="joint")
    figs.append(("The joint profile", "profile.png"))
    return figs


def _history_figures(run, h: pd.DataFrame, summary: dict) -> list:
    """The curves against shear displacement: stresses and dilation, cracks, contacts across
    the joint and the measurement circles."""
    u = h["shear_displacement_m"].to_numpy()
    figs = []
    marks = {}
    if summary["barton_peak_shear_stress_pa"] is not None:
        marks["Barton peak"] = summary["barton_peak_shear_stress_pa"]
    if summary["patton_peak_shear_stress_pa"] is not None:
        marks["Patton peak"] = summary["patton_peak_shear_stress_pa"]
    plots.two_axes(
        run.path("shear_stress.png"),
        u,
        {
            "shear stress (box reaction)": h["shear_stress_pa"].to_numpy(),
            "shear stress (joint contacts)": h["shear_stress_contacts_pa"].to_numpy(),
        },
        {"normal displacement": h["normal_displacement_m"].to_numpy()},
        xlabel="shear displacement",
        left_label="shear stress",
        right_label="normal displacement (dilation +)",
        marks=marks,
        points={"peak": (summary["shear_displacement_at_peak_m"], summary["peak_shear_stress_pa"])},
    )
    figs.append(
        ("Shear stress and normal displacement against shear displacement", "shear_stress.png")
    )
    plots.curves(
        run.path("normal_stress.png"),
        u,
        {
            "applied": h["normal_stress_pa"].to_numpy(),
            "target": h["normal_stress_target_pa"].to_numpy(),
        },
        xlabel="shear displacement",
        ylabel="normal stress",
    )
    figs.append(
        (
            "Normal stress: applied by the servo and its target (CNS: sigma_n0 + k_cns delta_n)",
            "normal_stress.png",
        )
    )
    plots.curves(
        run.path("cracks.png"),
        u,
        {"tension": h["cracks_tension"].to_numpy(), "shear": h["cracks_shear"].to_numpy()},
        xlabel="shear displacement",
        ylabel="cracks",
        yunit="",
    )
    figs.append(("Cumulative cracks by mode against shear displacement", "cracks.png"))
    plots.curves(
        run.path("joint_contacts.png"),
        u,
        {"contacts across the joint": h["joint_contacts"].to_numpy()},
        xlabel="shear displacement",
        ylabel="active contacts",
        yunit="",
    )
    figs.append(("Active contacts across the joint", "joint_contacts.png"))
    circles = [c for c in h.columns if c.startswith("circle") and c.endswith("_shear_stress_pa")]
    if circles:
        plots.curves(
            run.path("circles.png"),
            u,
            {c.split("_")[0]: h[c].to_numpy() for c in circles},
            xlabel="shear displacement",
            ylabel="shear stress in the measurement circles",
        )
        figs.append(("Shear stress in the measurement circles along the joint", "circles.png"))
    return figs


def finish(run, cfg, world, box, loop, snaps) -> dict:
    """Write everything a finished run leaves; returns the summary."""
    if loop.peak_bytes is not None:
        loop.write_peak(snaps)
    peak_world = loop.peak_world()
    snaps.write(world, loop.state["last_displacement_m"], "end")
    loop.clock()
    h = pd.read_csv(run.path("history.csv"))
    summary = summarize(cfg, h, loop.state, world)
    run.write_cracks(world.cracks())
    run.write_summary(summary)
    polyline = np.asarray(loop.state["polyline"])
    figs = figures(run, cfg, h, summary, world, peak_world, polyline, box)
    title = (
        f"Direct shear ({summary['boundary_condition']}), "
        f"sigma_n0 = {cfg.normal.stress / 1e6:g} MPa"
    )
    write_report(
        run,
        title,
        summary,
        cfg,
        figures=figs,
        tables=[("History", "history.csv")],
        headline=headline(summary),
        cautions=cautions(summary),
    )
    return summary
