"""Pieces every specimen lab test shares: config blocks, the run folder, the figures."""

from __future__ import annotations

import warnings

from pydantic import Field

from jointlab.config import StrictModel
from jointlab.lab.platen.analysis import PostPeakStop
from jointlab.lab.platen.platens import PlatenRun
from jointlab.results import plots
from jointlab.results.progress import Progress, StageLog
from jointlab.results.report import write_report
from jointlab.results.store import RunFolder
from jointlab.specimen import Specimen, build_specimen
from jointlab.specimen.jointed import LAW_NAMES
from jointlab.theory.inertial import QUASI_STATIC_LIMIT, inertial_number
from jointlab.units import Rate, Stress


class LoadingConfig(StrictModel):
    """Platen loading. The default strain rate keeps the inertial number I = rate d
    sqrt(rho / P) near 1e-5 for lab-strength rock (d ~ 1 mm, P ~ 10 MPa): well inside the
    quasi-static range (I < 1e-3) while the test still ends in minutes."""

    strain_rate: Rate = Field(default=0.5, gt=0)
    # Small beside any rock's strength, large enough for the servo to find the specimen.
    seating_stress: Stress = Field(default=1e4, gt=0)
    sample_every: int = Field(default=200, ge=1, description="steps between history samples")
    max_steps: int = Field(default=20_000_000, ge=1)


class StopConfig(StrictModel):
    """When to stop: the stress has fallen to drop_fraction of its peak (after min_strain),
    or the strain reached max_strain."""

    drop_fraction: float = Field(default=0.7, gt=0, lt=1)
    max_strain: float = Field(default=0.02, gt=0)
    min_strain: float = Field(default=5e-4, ge=0)

    def rule(self) -> PostPeakStop:
        return PostPeakStop(self.drop_fraction, self.max_strain, self.min_strain)


def quasi_static_check(rate: float, specimen: Specimen, pressure: float) -> float:
    """The inertial number of the test (docs/theory.md, "Inertial number"), with a warning above
    1e-3."""
    d = specimen.r_min + specimen.r_max  # mean diameter of the size range
    rho = specimen.packing.density
    # The confining pressure of the grains: the test's stress, or at least the locked-in one.
    i = inertial_number(rate, d, rho, max(pressure, specimen.isotropic_stress_pa, 1.0))
    if i > QUASI_STATIC_LIMIT:
        warnings.warn(
            f"inertial number {i:.2e} is above {QUASI_STATIC_LIMIT:g}: the test is not "
            "quasi-static; lower loading.strain_rate",
            stacklevel=2,
        )
    return i


def progress_callback(label: str, target_strain: float, enabled: bool | None):
    """A Progress line driven by the platen loop's samples."""
    bar = Progress(label, target_strain, unit="", watch="stress", watch_unit="MPa", enabled=enabled)

    def update(s: dict[str, float]) -> None:
        bar.update(s["strain"], s["stress"], steps=int(s["steps"]))

    return bar, update


def write_history(run: RunFolder, result: PlatenRun) -> None:
    with run.history() as h:
        cols = result.columns
        for k in range(len(cols["step"])):
            h.append({name: values[k] for name, values in cols.items()})


def standard_figures(
    run: RunFolder,
    specimen: Specimen,
    result: PlatenRun,
    stress_label: str,
    strain_label: str = "axial strain",
) -> list[tuple[str, str]]:
    """Stress-strain, cracks-strain, crack map and force chains at the end."""
    w = specimen.world
    eps = result.array("axial_strain")
    figs = []
    series = {stress_label: result.array("axial_stress_pa")}
    plots.curves(
        run.path("stress_strain.png"),
        eps * 100,
        series,
        xlabel=f"{strain_label} (%)",
        ylabel="stress",
        xunit="",
        yunit="MPa",
    )
    figs.append((f"{stress_label} against {strain_label} (%)", "stress_strain.png"))
    if "lateral_strain" in result.columns:
        plots.curves(
            run.path("strains.png"),
            eps * 100,
            {"lateral strain (%)": result.array("lateral_strain") * 100},
            xlabel=f"{strain_label} (%)",
            ylabel="lateral strain (%)",
            xunit="",
            yunit="",
        )
        figs.append(("Lateral against axial strain (%)", "strains.png"))
    plots.curves(
        run.path("cracks.png"),
        eps * 100,
        {"tension": result.array("cracks_tension"), "shear": result.array("cracks_shear")},
        xlabel=f"{strain_label} (%)",
        ylabel="cracks",
        xunit="",
        yunit="",
    )
    figs.append((f"Cumulative cracks by mode against {strain_label} (%)", "cracks.png"))
    walls = w.wall_segments
    plots.crack_map(run.path("crack_map.png"), w.positions, w.radii, w.cracks(), walls=walls)
    figs.append(("Cracks at the end, coloured by mode", "crack_map.png"))
    plots.world_force_chains(run.path("force_chains.png"), w)
    figs.append(("Contact forces at the end", "force_chains.png"))
    return figs


def specimen_summary(specimen: Specimen) -> dict[str, float]:
    return {
        "particles": specimen.particles,
        "porosity": specimen.porosity,
        "specimen_width_m": specimen.width,
        "specimen_height_m": specimen.height,
        "generation_seconds": specimen.seconds,
    }


def run_specimen_test(
    cfg,
    out,
    *,
    test: str,
    title: str,
    load,
    summarize,
    overwrite: bool,
    progress: bool | None,
    stress_label: str,
    strain_label: str = "axial strain",
) -> dict:
    """The run of every single-specimen test: open the run folder, record the config and
    provenance, build the specimen, `load(cfg, specimen, progress) -> PlatenRun`,
    `summarize(cfg, specimen, result) -> dict`, then write the history, cracks, summary, a final
    VTK snapshot, the figures and the report. Returns the summary."""
    run = RunFolder(out, overwrite=overwrite)
    run.begin(cfg, seed=cfg.specimen.seed, threads=cfg.threads, test=test)
    specimen = build_specimen(
        cfg.specimen,
        cfg.material,
        threads=cfg.threads,
        progress=StageLog("specimen genesis", enabled=progress),
    )
    result = load(cfg, specimen, progress)
    summary = summarize(cfg, specimen, result)
    write_history(run, result)
    run.write_cracks(specimen.world.cracks())
    run.write_summary(summary)
    # A specimen without a joint has the rock and the platens only.
    snaps = run.snapshots(law_names=LAW_NAMES[:2])
    snaps.write(specimen.world, specimen.world.time, "end")
    figs = standard_figures(run, specimen, result, stress_label, strain_label)
    write_report(run, title, summary, cfg, figures=figs, tables=[("History", "history.csv")])
    return summary


def make_runner(
    *, test: str, title: str, load, summarize, stress_label: str, strain_label: str = "axial strain"
):
    """The public `run_<test>(cfg, out, *, overwrite=False, progress=None) -> summary` of a
    single-specimen test, built on :func:`run_specimen_test`."""

    def run(cfg, out, *, overwrite: bool = False, progress: bool | None = None) -> dict:
        return run_specimen_test(
            cfg,
            out,
            test=test,
            title=title,
            load=load,
            summarize=summarize,
            overwrite=overwrite,
            progress=progress,
            stress_label=stress_label,
            strain_label=strain_label,
        )

    run.__doc__ = f"Build the specimen, run the {title}, write the run folder; return the summary."
    run.__name__ = f"run_{test}"
    return run


def run_stats(result: PlatenRun) -> dict:
    """How the loading stage ended, for the summary."""
    return {
        "stop_reason": result.stop_reason,
        "steps": result.steps,
        "wall_seconds": result.wall_seconds,
        "engine_fraction": result.engine_seconds / result.wall_seconds
        if result.wall_seconds
        else 1.0,
    }
