"""Biaxial test: servo-controlled confinement sigma_3 on the side walls, axial loading
by the platens at a constant strain rate; the peak axial stress at each confinement, and a
Mohr-Coulomb fit over several confinements. Compression positive.

Mohr-Coulomb in principal stresses: sigma_1 = a + b sigma_3 with b = (1 + sin phi) / (1 - sin
phi) and a = 2 c cos(phi) / (1 - sin phi), so a least-squares line through the peaks gives
phi = asin((b - 1) / (b + 1)) and c = a (1 - sin phi) / (2 cos phi) (Jaeger, Cook & Zimmerman,
Fundamentals of Rock Mechanics, ch. 4).
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
from pydantic import Field, field_validator

from jointlab.engine import World
from jointlab.errors import JointlabError
from jointlab.lab.cracks import crack_summary
from jointlab.lab.platen.analysis import peak
from jointlab.lab.platen.common import (
    LoadingConfig,
    StopConfig,
    progress_callback,
    quasi_static_check,
    specimen_summary,
)
from jointlab.lab.platen.platens import PlatenRun, drive_platens
from jointlab.lab.specimen_test import SpecimenTest
from jointlab.results import plots
from jointlab.results.report import write_report
from jointlab.results.store import RunFolder
from jointlab.specimen import Specimen, build_specimen
from jointlab.units import Stress


class BiaxialConfig(SpecimenTest):
    confining_stresses: list[Stress] = Field(min_length=1)
    loading: LoadingConfig = Field(default_factory=LoadingConfig)
    stop: StopConfig = Field(default_factory=StopConfig)

    @field_validator("confining_stresses")
    @classmethod
    def _positive(cls, v: list[float]) -> list[float]:
        if any(s <= 0 for s in v):
            raise ValueError("every confining stress must be > 0")
        return v


@dataclasses.dataclass(frozen=True)
class MohrCoulombPrincipal:
    cohesion: float
    friction_angle_deg: float
    r2: float
    intercept: float
    slope: float


def fit_principal(sigma3, sigma1) -> MohrCoulombPrincipal:
    """Least-squares sigma_1 = a + b sigma_3, turned into c and phi (see the module doc)."""
    s3, s1 = np.asarray(sigma3, float), np.asarray(sigma1, float)
    if s3.size < 2 or np.ptp(s3) == 0:
        raise JointlabError("a Mohr-Coulomb fit needs peaks at two or more confining stresses")
    b, a = np.polyfit(s3, s1, 1)
    if b <= 1:
        raise JointlabError(f"peaks do not rise with confinement (slope {b:.3f} <= 1): no fit")
    sin_phi = (b - 1) / (b + 1)
    phi = math.asin(sin_phi)
    c = a * (1 - sin_phi) / (2 * math.cos(phi))
    pred = a + b * s3
    ss_tot = float(np.sum((s1 - s1.mean()) ** 2))
    r2 = 1.0 - float(np.sum((s1 - pred) ** 2)) / ss_tot if ss_tot > 0 else 1.0
    return MohrCoulombPrincipal(c, math.degrees(phi), r2, float(a), float(b))


def _copy(specimen: Specimen) -> Specimen:
    return dataclasses.replace(
        specimen, world=World.from_bytes(specimen.world.to_bytes()), walls=dict(specimen.walls)
    )


def confine_and_load(
    cfg: BiaxialConfig, specimen: Specimen, sigma3: float, progress: bool | None = None
) -> PlatenRun:
    """Consolidate isotropically to sigma3 (all four walls on servos), then load axially with
    the side servos holding sigma3."""
    w, walls = specimen.world, specimen.walls
    h, wd = specimen.height, specimen.width
    v = 0.5 * cfg.loading.strain_rate * h
    # A dilating specimen widens faster than the platens close (several times, after the
    # peak): the side servos must be allowed to outrun the platens.
    vmax = 10 * v
    left = w.add_servo([walls["left"]], (1.0, 0.0), sigma3, area=h, vmax=vmax)
    right = w.add_servo([walls["right"]], (-1.0, 0.0), sigma3, area=h, vmax=vmax)
    top = w.add_servo([walls["top"]], (0.0, -1.0), sigma3, area=wd, vmax=vmax)
    bottom = w.add_servo([walls["bottom"]], (0.0, 1.0), sigma3, area=wd, vmax=vmax)
    for _ in range(400):
        w.cycle(500)
        if all(
            abs(w.servo(s)["measured_stress"] - sigma3) <= 0.01 * sigma3
            for s in (left, right, top, bottom)
        ):
            break
    w.set_servo_enabled(top, False)
    w.set_servo_enabled(bottom, False)
    bar, update = progress_callback(
        f"biaxial sigma3 = {sigma3 / 1e6:g} MPa", cfg.stop.max_strain, progress
    )
    with bar:
        return drive_platens(
            w,
            top=walls["top"],
            bottom=walls["bottom"],
            velocity=v,
            length0=h,
            stress_per_force=1.0 / wd,
            stop=cfg.stop.rule(),
            sample_every=cfg.loading.sample_every,
            max_steps=cfg.loading.max_steps,
            progress=update,
            extra=lambda w: {
                "confining_stress_measured_pa": 0.5
                * (w.servo(left)["measured_stress"] + w.servo(right)["measured_stress"])
            },
        )


def _test_at(
    run: RunFolder, cfg: BiaxialConfig, base: Specimen, i: int, s3: float, progress: bool | None
) -> tuple[PlatenRun, dict]:
    """The test at the i-th confining stress s3, on a copy of the generated specimen: its
    history goes into history_i; returns the loading stage and the test's row of the summary."""
    spec = _copy(base)
    result = confine_and_load(cfg, spec, s3, progress)
    _, eps_peak, s1 = peak(result.array("axial_strain"), result.array("axial_stress_pa"))
    with run.history(f"history_{i}") as hist:
        for k in range(len(result.columns["step"])):
            hist.append({"confining_stress_pa": s3, **{n: v[k] for n, v in result.columns.items()}})
    row = {
        "confining_stress_pa": s3,
        "peak_axial_stress_pa": s1,
        "axial_strain_at_peak": eps_peak,
        **crack_summary(spec.world),
        "stop_reason": result.stop_reason,
    }
    return result, row


def run_biaxial(
    cfg: BiaxialConfig,
    out: str | Path,
    *,
    overwrite: bool = False,
    progress: bool | None = None,
) -> dict:
    """One specimen, tested at each confining stress from the same generated state."""
    run = RunFolder(out, overwrite=overwrite)
    run.begin(cfg, seed=cfg.specimen.seed, threads=cfg.threads, test="biaxial")
    base = build_specimen(cfg.specimen, cfg.material, threads=cfg.threads)
    peaks, curves, rows = [], {}, []
    for i, s3 in enumerate(cfg.confining_stresses):
        result, row = _test_at(run, cfg, base, i, s3, progress)
        peaks.append(row["peak_axial_stress_pa"])
        curves[f"sigma3 = {s3 / 1e6:g} MPa"] = (
            result.array("axial_strain") * 100,
            result.array("axial_stress_pa"),
        )
        rows.append(row)
    summary: dict = {
        "tests": rows,
        **specimen_summary(base),
        "inertial_number": quasi_static_check(
            cfg.loading.strain_rate, base, min(cfg.confining_stresses)
        ),
    }
    run.write_table(
        "peaks", {"confining_stress_pa": cfg.confining_stresses, "peak_axial_stress_pa": peaks}
    )
    figs = []
    plots.curves(
        run.path("stress_strain.png"),
        None,
        curves,
        xlabel="axial strain (%)",
        ylabel="axial stress",
        xunit="",
        yunit="MPa",
    )
    figs.append(("Axial stress against axial strain at each confinement", "stress_strain.png"))
    if len(peaks) >= 2:
        fit = fit_principal(cfg.confining_stresses, peaks)
        summary.update(
            cohesion_pa=fit.cohesion,
            friction_angle_deg=fit.friction_angle_deg,
            mohr_coulomb_r2=fit.r2,
        )
        s3 = np.linspace(0, max(cfg.confining_stresses), 50)
        plots.curves(
            run.path("envelope.png"),
            None,
            {
                "peaks": (np.asarray(cfg.confining_stresses), np.asarray(peaks)),
                "Mohr-Coulomb fit": (s3, fit.intercept + fit.slope * s3),
            },
            xlabel="confining stress",
            ylabel="peak axial stress",
            xunit="MPa",
            yunit="MPa",
        )
        figs.append(
            ("Peak axial stress against confinement, with the Mohr-Coulomb fit", "envelope.png")
        )
    run.write_summary(summary)
    write_report(run, "Biaxial tests", summary, cfg, figures=figs, tables=[("Peaks", "peaks.csv")])
    return summary
