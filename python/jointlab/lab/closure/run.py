"""Joint closure test (the improved shear box genesis study, section 3.5, Fig. 8).

A jointed specimen between two frictionless platens (the genesis box's side walls removed) is
seated, then loaded normally to a target stress and unloaded, for one or more cycles. The
platens move at a constant velocity; each branch ends once the platen stress passes its level
(checked every ``sample_every`` steps, so it may overshoot by one sample).

Recorded (history.csv/.parquet, SI, compression and closing positive): ``normal_stress_pa`` (mean
platen force / specimen width), ``joint_normal_stress_pa`` (the vertical force the contacts across
the joint transmit / its projected length), ``joint_closure_m`` (from the discs on both sides:
:class:`~jointlab.lab.closure.joint_gauge.JointGauge`), ``platen_displacement_m`` (how far the
platens closed, rock included), ``engine_closure_m`` and ``engine_max_closure_m`` (mean and largest
closure of the contacts across the joint, from their forces), ``joint_contacts``, ``cycle``,
``branch`` (+1 loading, -1 unloading), ``step``. Every closure is measured from the seated state.
The two stresses agree once the platens are seated (0.1% at 1 MPa in the test specimens), but the
platen force chatters by some 30 kPa at the start of loading as the platen contacts pick up speed;
the joint's own stress does not, so it is the one the curve, the fits and the figures use.

The summary compares the first loading branch with the set law (its closure at each stress,
measured from the seating stress) and with what the specimen's own contacts give for rigid
blocks (:func:`~jointlab.lab.closure.theory.rigid_block_closure`, for the joint's closure
mode), and fits the Barton-Bandis
hyperbola to it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydantic import Field, model_validator

from jointlab.lab.closure.joint_gauge import JointGauge, joint_contact_closures, joint_normal_force
from jointlab.lab.closure.theory import (
    ClosureCurve,
    calibrate_micro_law,
    law_closure,
    rigid_block_closure,
)
from jointlab.lab.cracks import crack_summary
from jointlab.lab.platen.common import (
    LoadingConfig,
    quasi_static_check,
    specimen_summary,
    write_history,
)
from jointlab.lab.platen.platens import PlatenRun, drive_platens, seat_platens
from jointlab.lab.platen.ucs import load_platens_only
from jointlab.lab.specimen_test import SpecimenTest
from jointlab.results import plots
from jointlab.results.progress import Progress
from jointlab.results.report import write_report
from jointlab.results.store import RunFolder
from jointlab.specimen.joint_config import JointConfig, SmoothJointConfig
from jointlab.specimen.jointed import (
    JOINT_LAW,
    LAW_NAMES,
    JointedSpecimen,
    build_jointed_specimen,
)
from jointlab.theory.bandis import fit_hyperbola
from jointlab.units import Stress, Velocity

# The deviations are taken over the loading points above this fraction of the peak stress:
# below it a closure of a few microns is compared, where a 0.1 um wobble is already 3%.
COMPARE_FROM = 0.1
# calibrate_joint: the stresses the micro law is fitted at, evenly from COMPARE_FROM of the
# target to it (the range the deviations are reported over).
CALIBRATION_POINTS = 40
# The initial stiffness is the tangent at the seated start of a parabola through the first
# loading points up to this fraction of the peak.
INITIAL_FRACTION = 0.1


class ClosureLoading(LoadingConfig):
    """Normal loading of the closure test.

    Rate: ``velocity`` (each platen's speed) or ``strain_rate`` (the platens close at
    strain_rate x height in all; default 0.5 /s, as the platen tests), not both. At the default
    a 20 mm specimen loads at 5 mm/s per platen, inertial number ~1e-5: the measured curve of
    the test specimens did not move (0.1%) between 5 and 20 mm/s. ``unload_stress`` (default
    the seating stress) ends each unloading branch. ``gauge_band``: thickness of the disc band
    on each side of the joint that measures the closure, in mean disc diameters.

    ``calibrate_joint``: the joint law's ``sj_bb_kini`` and ``sj_bb_vm`` are the joint's
    macroscopic closure curve (the set law), not each contact's: once seated, the contacts'
    own values are fitted so that this joint's rigid-block sum follows the set law from
    COMPARE_FROM of the target stress to it
    (:func:`~jointlab.lab.closure.theory.calibrate_micro_law`), and the test runs with them.
    The summary gives them (``micro_sj_bb_kini_pa_per_m``, ``micro_sj_bb_vm_m``), to copy into
    ``[joint.law]`` of a shear test on the same specimen.
    """

    target_stress: Stress = Field(gt=0)
    velocity: Velocity | None = Field(default=None, gt=0)
    cycles: int = Field(default=1, ge=1, le=1000)
    unload_stress: Stress | None = Field(default=None, gt=0)
    gauge_band: float = Field(default=3.0, gt=0)
    sample_every: int = Field(default=100, ge=1, description="steps between history samples")
    calibrate_joint: bool = False

    @model_validator(mode="after")
    def _levels(self) -> ClosureLoading:
        if self.velocity is not None and "strain_rate" in self.model_fields_set:
            raise ValueError("give loading.velocity or loading.strain_rate, not both")
        low = max(self.seating_stress, self.unload_stress or 0.0)
        if not self.target_stress > low:
            raise ValueError(
                f"loading.target_stress ({self.target_stress} Pa) must exceed the seating and "
                f"unload stresses ({low} Pa)"
            )
        return self

    def platen_velocity(self, height: float) -> float:
        """Each platen's speed (m/s) for a specimen of this height (m)."""
        return self.velocity if self.velocity is not None else 0.5 * self.strain_rate * height

    @property
    def unload_level(self) -> float:
        return self.seating_stress if self.unload_stress is None else self.unload_stress


class ClosureConfig(SpecimenTest):
    joint: JointConfig
    loading: ClosureLoading

    @model_validator(mode="after")
    def _calibration(self) -> ClosureConfig:
        if self.loading.calibrate_joint and not self.joint.law.barton_bandis:
            raise ValueError(
                "loading.calibrate_joint fits the joint's Barton-Bandis k_ini and V_m: give the "
                "joint law sj_bb_kini, sj_bb_vm, sj_bb_kwall and sj_bb_dmax instead of sj_kn"
            )
        return self


@dataclass(frozen=True)
class StressLevel:
    """Stop rule of one branch: the stress has risen to (or fallen to) `level`."""

    level: float
    rising: bool

    def reason(self, strain: float, stress: float, peak: float) -> str:
        if self.rising and stress >= self.level:
            return "target stress reached"
        if not self.rising and stress <= self.level:
            return "unloaded"
        return ""


@dataclass
class ClosureRun:
    """What the loading stage gives: the merged history and the state it started from."""

    history: PlatenRun
    expected: ClosureCurve
    start_stress: float
    velocity: float
    start_contacts: int
    start_bonds: int
    # The contacts' own law: the set one, or the calibrated one (calibrate_joint).
    micro_law: SmoothJointConfig
    # calibrate_joint: the relative closure difference from the set law the calibrated
    # rigid-block sum leaves at the calibration stresses (None without calibration).
    calibration_residual: np.ndarray | None = None


def load_closure(
    js: JointedSpecimen, loading: ClosureLoading, progress: bool | None = None
) -> ClosureRun:
    """Seat, then load and unload the jointed specimen `js` for `loading.cycles` cycles."""
    spec, w = js.specimen, js.world
    top, bottom = load_platens_only(spec)
    width, height = spec.width, spec.height
    v = loading.platen_velocity(height)
    law, residual = _seat(js, loading, top, bottom, v)
    start_stress = joint_normal_force(w, js.upper) / js.length
    gauge = JointGauge(w, js.polyline, js.upper, loading.gauge_band * (spec.r_min + spec.r_max))
    expected = rigid_block_closure(
        w, js.polyline, js.upper, law, js.length, js.section_scale, w.joint_reference(js.joint)
    )
    start_contacts = len(joint_contact_closures(w, js.upper, law, js.section_scale))
    start_bonds = w.bond_counts()[0]
    d0 = w.wall_displacements.copy()
    state = {"cycle": 1, "branch": 1}

    def extra(world) -> dict[str, float]:
        d = world.wall_displacements - d0
        delta = joint_contact_closures(world, js.upper, law, js.section_scale)
        return {
            "joint_closure_m": gauge(world),
            "joint_normal_stress_pa": joint_normal_force(world, js.upper) / js.length,
            "platen_displacement_m": d[bottom, 1] - d[top, 1],
            "engine_closure_m": float(delta.mean()) if delta.size else 0.0,
            "engine_max_closure_m": float(delta.max()) if delta.size else 0.0,
            "joint_contacts": delta.size,
            **state,
        }

    merged = PlatenRun()

    def finish() -> ClosureRun:
        args = (start_stress, v, start_contacts, start_bonds, law, residual)
        return ClosureRun(merged, expected, *args)

    for cycle in range(1, loading.cycles + 1):
        for branch in (1, -1):
            state.update(cycle=cycle, branch=branch)
            rising = branch == 1
            level = loading.target_stress if rising else loading.unload_level
            now = merged.columns.get("normal_stress_pa", [start_stress])[-1]
            name = "loading" if rising else "unloading"
            bar = Progress(
                f"closure cycle {cycle}/{loading.cycles} {name}",
                level,
                start=now if now != level else 0.0,
                unit="MPa",
                watch="closure",
                watch_unit="mm",
                enabled=progress,
            )
            with bar:
                part = drive_platens(
                    w,
                    top=top,
                    bottom=bottom,
                    velocity=v * branch,
                    length0=height,
                    stress_per_force=1.0 / width,
                    stop=StressLevel(level, rising),
                    sample_every=loading.sample_every,
                    max_steps=max(loading.max_steps - merged.steps, 1),
                    extra=extra,
                    progress=lambda s, bar=bar: bar.update(s["stress"], steps=int(s["steps"])),
                )
            _append(merged, part)
            if not part.stop_reason or part.stop_reason.startswith("step limit"):
                return finish()
    merged.stop_reason = f"{loading.cycles} cycle(s) done"
    return finish()


def _seat(
    js: JointedSpecimen, loading: ClosureLoading, top: int, bottom: int, v: float
) -> tuple[SmoothJointConfig, np.ndarray | None]:
    """Seat the platens (again after the joint's sections are normalised, and after a
    calibration of the joint law, which this does if asked); returns the law the test runs
    with and the calibration's residual (None without one)."""
    w, law, width = js.world, js.config.law, js.specimen.width
    seat_platens(w, top=top, bottom=bottom, area=width, stress=loading.seating_stress, vmax=v)
    if js.normalize_sections() != 1.0:
        # The joint's forces changed by the factor: seat it again on its own sections.
        seat_platens(w, top=top, bottom=bottom, area=width, stress=loading.seating_stress, vmax=v)
    residual = None
    if loading.calibrate_joint:
        stresses = np.linspace(COMPARE_FROM, 1.0, CALIBRATION_POINTS) * loading.target_stress
        start = joint_normal_force(w, js.upper) / js.length
        args = (w, js.polyline, js.upper, law, js.length, js.section_scale)
        law, residual = calibrate_micro_law(*args, stresses, start, w.joint_reference(js.joint))
        law.engine_law().define(w, JOINT_LAW)
        # The contacts' forces follow the new law from their closures: seat them again.
        seat_platens(w, top=top, bottom=bottom, area=width, stress=loading.seating_stress, vmax=v)
    return law, residual


def _append(merged: PlatenRun, part: PlatenRun) -> None:
    """One branch's samples onto the test's history, with the test's column names (the
    branch-relative axial strain of the platen loop is left out)."""
    for k, values in part.columns.items():
        if k == "axial_strain":
            continue
        name = "normal_stress_pa" if k == "axial_stress_pa" else k
        merged.columns.setdefault(name, []).extend(values)
    merged.steps += part.steps
    merged.wall_seconds += part.wall_seconds
    merged.engine_seconds += part.engine_seconds
    merged.stop_reason = part.stop_reason


def initial_stiffness(closure, stress, fraction: float = INITIAL_FRACTION) -> float:
    """Tangent dsigma/dclosure (Pa/m) at the start of a loading branch: the slope at its first
    point of the least-squares parabola through the points up to `fraction` of its peak
    stress rise (at least the first four). A parabola, not a line: over the first 10% of a
    Barton-Bandis curve the secant is already ~10% stiffer than k_ini."""
    d, s = np.asarray(closure, float), np.asarray(stress, float)
    rise = s - s[0]
    n = max(int(np.searchsorted(np.maximum.accumulate(rise), fraction * rise.max())) + 1, 4)
    _, c1, _ = np.polyfit(d[:n] - d[0], s[:n], 2)
    return float(c1)


def _relative(measured, reference) -> np.ndarray:
    return np.asarray(measured, float) / np.asarray(reference, float) - 1.0


def summarize(cfg: ClosureConfig, js: JointedSpecimen, run: ClosureRun) -> dict:
    h, law = run.history, cfg.joint.law
    s, d = h.array("joint_normal_stress_pa"), h.array("joint_closure_m")
    first = (h.array("cycle") == 1) & (h.array("branch") == 1)
    s1, d1 = s[first], d[first]
    peak = float(s1.max())
    s0 = run.start_stress
    cmp = s1 >= COMPARE_FROM * peak
    # The set law's closure from the seating stress on, as the gauge measures it.
    set_d = law_closure(law, s1[cmp]) - law_closure(law, s0)
    exp_d = run.expected.closure(s1[cmp])
    dev_set = _relative(d1[cmp], set_d)
    dev_exp = _relative(d1[cmp], exp_d)
    out: dict = {
        "target_normal_stress_pa": cfg.loading.target_stress,
        "max_normal_stress_pa": float(h.array("normal_stress_pa").max()),
        "max_joint_normal_stress_pa": float(s.max()),
        "seated_normal_stress_pa": s0,
        "max_closure_m": float(d.max()),
        "max_engine_closure_m": float(h.array("engine_max_closure_m").max()),
        "residual_closure_m": float(d[-1]),
        "initial_normal_stiffness_pa_per_m": initial_stiffness(d1, s1),
        "set_law_max_deviation_fraction": float(dev_set[np.argmax(np.abs(dev_set))]),
        "set_law_deviation_at_peak_fraction": float(dev_set[-1]),
        "joint_area_fraction": run.expected.area_fraction,
        "joint_section_scale": js.section_scale,
        "rigid_block_initial_stiffness_pa_per_m": _tangent(run.expected),
        "rigid_block_max_deviation_fraction": float(dev_exp[np.argmax(np.abs(dev_exp))]),
        "joint_contacts_start": run.start_contacts,
        "joint_contacts_peak": int(h.array("joint_contacts")[first][np.argmax(s1)]),
        "calibrated_joint": run.calibration_residual is not None,
    }
    if run.calibration_residual is not None:
        r = run.calibration_residual
        out |= {
            "micro_sj_bb_kini_pa_per_m": run.micro_law.sj_bb_kini,
            "micro_sj_bb_vm_m": run.micro_law.sj_bb_vm,
            "calibration_max_deviation_fraction": float(r[np.argmax(np.abs(r))]),
        }
    # The hyperbola is fitted where no contact has passed d_max yet (beyond it the wall's
    # stiffness, not the hyperbola, takes the load).
    fit = first & (s > s0)
    if law.barton_bandis:
        fit &= h.array("engine_max_closure_m") < law.sj_bb_dmax
    if fit.sum() >= 3:
        k, vm = fit_hyperbola(d[fit], s[fit], start_stress=s0)
        out["bb_fit_kini_pa_per_m"] = k
        out["bb_fit_vm_m"] = vm
        if law.barton_bandis:
            out["bb_fit_kini_difference_fraction"] = k / law.sj_bb_kini - 1.0
            out["bb_fit_vm_difference_fraction"] = vm / law.sj_bb_vm - 1.0
    rate = 2 * run.velocity / js.specimen.height
    out |= {
        "platen_velocity_m_per_s": run.velocity,
        "inertial_number": quasi_static_check(rate, js.specimen, peak),
        **crack_summary(js.world),
        **specimen_summary(js.specimen),
        "stop_reason": h.stop_reason,
        "steps": h.steps,
        "wall_seconds": h.wall_seconds,
    }
    return out


def _tangent(expected: ClosureCurve) -> float:
    # Central difference over 1 nm: far below any closure, far above round-off of a um.
    return (expected.stress(1e-9) - expected.stress(-1e-9)) / 2e-9


def figures(run: RunFolder, cfg: ClosureConfig, js: JointedSpecimen, res: ClosureRun):
    h, law = res.history, cfg.joint.law
    s, d = h.array("joint_normal_stress_pa"), h.array("joint_closure_m")
    grid = np.linspace(res.start_stress, s.max(), 200)
    series = {
        "measured (discs on both sides)": (d, s),
        "set law": (law_closure(law, grid) - law_closure(law, res.start_stress), grid),
        "rigid blocks on this joint's contacts": (res.expected.closure(grid), grid),
    }
    if law.barton_bandis:
        series["maximum allowed closure"] = (np.full(2, law.sj_bb_dmax), np.array([0, s.max()]))
    plots.curves(
        run.path("closure.png"),
        None,
        series,
        xlabel="joint closure",
        ylabel="normal stress",
        title="Normal stress against joint closure",
    )
    plots.curves(
        run.path("platens.png"),
        None,
        {
            "joint closure (discs)": (d, s),
            "platen displacement (joint and rock)": (h.array("platen_displacement_m"), s),
            "engine: mean contact closure": (h.array("engine_closure_m"), s),
        },
        xlabel="closure or displacement",
        ylabel="normal stress",
    )
    w = js.world
    plots.world_force_chains(run.path("force_chains.png"), w)
    return [
        ("Normal stress against joint closure, the set law and the rigid-block sum", "closure.png"),
        ("Joint closure and platen displacement against normal stress", "platens.png"),
        ("Contact forces at the end", "force_chains.png"),
    ]


def run_closure(
    cfg: ClosureConfig,
    out,
    *,
    overwrite: bool = False,
    progress: bool | None = None,
    base_dir: Path | None = None,
) -> dict:
    """Build the jointed specimen, run the closure test, write the run folder; return the
    summary. `base_dir`: where a relative joint profile path is looked up (the config's
    folder)."""
    run = RunFolder(out, overwrite=overwrite)
    run.begin(cfg, seed=cfg.specimen.seed, threads=cfg.threads, test="closure")
    js = build_jointed_specimen(
        cfg.specimen, cfg.material, cfg.joint, threads=cfg.threads, base_dir=base_dir
    )
    res = load_closure(js, cfg.loading, progress)
    summary = summarize(cfg, js, res)
    write_history(run, res.history)
    run.write_cracks(js.world.cracks())
    run.write_summary(summary)
    run.snapshots(law_names=LAW_NAMES).write(js.world, js.world.time, "end")
    figs = figures(run, cfg, js, res)
    tables = [("History", "history.csv")]
    write_report(run, "Joint closure test", summary, cfg, figures=figs, tables=tables)
    return summary


__all__ = [
    "ClosureConfig",
    "ClosureLoading",
    "ClosureRun",
    "StressLevel",
    "initial_stiffness",
    "load_closure",
    "run_closure",
    "summarize",
]
