"""The end of a direct shear run: summary.json, cracks, the last snapshots, figures, report."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from jointlab.results import plots
from jointlab.results.report import write_report
from jointlab.theory.barton import barton_peak_shear_strength
from jointlab.theory.patton import patton_peak_shear_strength

# The residual strength is the mean shear stress over the last tenth of the displacement.
RESIDUAL_FRACTION = 0.1
# The peak dilation angle is the slope of normal against shear displacement fitted over this
# fraction of the total displacement centred on the peak (at least 5 samples): one sample's
# slope is noise, a window of a few percent follows the curve.
DILATION_WINDOW = 0.05


def peak_dilation_angle_deg(u: np.ndarray, dn: np.ndarray, k: int) -> float:
    half = 0.5 * DILATION_WINDOW * float(u[-1])
    sel = np.flatnonzero(np.abs(u - u[k]) <= half)
    if sel.size < 5:
        lo = max(0, k - 2)
        sel = np.arange(lo, min(len(u), lo + 5))
    if sel.size < 2 or np.ptp(u[sel]) == 0:
        return math.nan
    slope = np.polyfit(u[sel], dn[sel], 1)[0]
    return math.degrees(math.atan(slope))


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


def _percent(measured: float, theory: float | None) -> float | None:
    return None if theory is None or theory == 0 else 100.0 * (measured - theory) / theory


def summarize(cfg, h: pd.DataFrame, state: dict) -> dict:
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
    barton = patton = None
    if th["jrc"] is not None and th["jcs"] is not None:
        barton = float(
            barton_peak_shear_strength(s0, jrc=th["jrc"], jcs=th["jcs"], phi_b_deg=th["phi_b_deg"])
        )
    if th["i_deg"] is not None:
        patton = float(patton_peak_shear_strength(s0, phi_b_deg=th["phi_b_deg"], i_deg=th["i_deg"]))
    last = h.iloc[-1]
    spec = state["specimen"]
    wall = state["wall_seconds"]
    return {
        "test": "direct shear",
        "boundary_condition": "CNS" if cfg.normal.k_cns is not None else "CNL",
        # Which closure mode the joint ran in: the default depends on how it was made.
        "joint_closure": cfg.joint.law.sj_closure,
        # Whether new joint contacts took the joint's mobilisation (sj_shear_start).
        "joint_shear_start": cfg.joint.law.sj_shear_start,
        # The joint's section factor (1 with PFC's sections, sj_sections = "disc").
        "joint_section_scale": state["joint_section_scale"],
        "normal_stress_pa": s0,
        "k_cns_pa_per_m": cfg.normal.k_cns,
        "peak_shear_stress_pa": float(tau[k]),
        "shear_displacement_at_peak_m": float(u[k]),
        "normal_stress_at_peak_pa": float(sn[k]),
        "residual_shear_stress_pa": float(tau[tail].mean()),
        "peak_dilation_angle_deg": peak_dilation_angle_deg(u, dn, k),
        "max_normal_displacement_m": float(dn.max()),
        "final_normal_displacement_m": float(dn[-1]),
        # How well the servo held: the largest |applied - target| over the shearing, as a
        # fraction of sigma_n0 (CNL) or of the range the target swept (CNS).
        "normal_stress_max_error": float(np.max(np.abs(sn - target)) / span),
        "barton_peak_shear_stress_pa": barton,
        "barton_difference_percent": _percent(float(tau[k]), barton),
        "patton_peak_shear_stress_pa": patton,
        "patton_difference_percent": _percent(float(tau[k]), patton),
        "jrc": th["jrc"],
        "jcs_pa": th["jcs"],
        "phi_b_deg": th["phi_b_deg"],
        "asperity_angle_deg": th["i_deg"],
        "cracks_tension": int(last["cracks_tension"]),
        "cracks_shear": int(last["cracks_shear"]),
        "broken_bond_fraction": float(last["broken_bond_fraction"]),
        "inertial_number": cfg.inertial_number(),
        "shear_velocity_m_per_s": cfg.velocity(),
        "shear_displacement_m": float(u[-1]),
        "stop_reason": state["stop_reason"],
        "particles": spec["particles"],
        # Disc centres outside the box at the end (history.csv has it at every sample).
        "particles_lost": int(last["particles_lost"]),
        "porosity": spec["porosity"],
        "bonds": spec["bonds"],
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


def figures(run, cfg, h: pd.DataFrame, summary: dict, world, peak_world, polyline) -> list:
    """The run's figures, as (caption, file) in the report's order: the history's curves,
    then the force chains at the peak, the crack map and the profile."""
    figs = _history_figures(run, h, summary)
    if peak_world is not None:
        plots.world_force_chains(
            run.path("force_chains_peak.png"), peak_world, title="contact forces at the peak"
        )
        figs.append(("Contact forces at the peak shear stress", "force_chains_peak.png"))
    plots.crack_map(
        run.path("crack_map.png"),
        world.positions,
        world.radii,
        world.cracks(),
        walls=world.wall_segments,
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
    summary = summarize(cfg, h, loop.state)
    run.write_cracks(world.cracks())
    run.write_summary(summary)
    figs = figures(run, cfg, h, summary, world, peak_world, np.asarray(loop.state["polyline"]))
    title = (
        f"Direct shear ({summary['boundary_condition']}), "
        f"sigma_n0 = {cfg.normal.stress / 1e6:g} MPa"
    )
    write_report(run, title, summary, figures=figs, tables=[("History", "history.csv")])
    return summary
