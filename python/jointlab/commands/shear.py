"""`jointlab shear CONFIG --out DIR`, `jointlab resume DIR` and `jointlab demo`.

``--normal-stress 0.4,1,2MPa`` (or ``--k-cns 0.5,1GPa/m``) runs one test per value in
parallel through Dask and writes an envelope folder beside them.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from jointlab.commands.checks import FORCE_HELP, no_partial_folder, preflight, with_threads
from jointlab.errors import JointlabError
from jointlab.lab.shear.cluster import SCHEDULER_TIMEOUT_S
from jointlab.units import parse_list

DEMO_CONFIG = Path(__file__).resolve().parent.parent / "data" / "demo_shear.toml"


def _print(summary: dict, out: Path) -> None:
    bound = " (the last sample: a lower bound)" if summary.get("peak_at_end") else ""
    typer.echo(
        f"peak shear stress: {summary['peak_shear_stress_pa'] / 1e6:.4g} MPa at "
        f"{summary['shear_displacement_at_peak_m'] * 1e3:.3g} mm{bound} "
        f"(sigma_n {summary['normal_stress_at_peak_pa'] / 1e6:.4g} MPa at the peak, "
        f"sigma_n0 {summary['normal_stress_set_pa'] / 1e6:g} MPa, {summary['boundary_condition']})"
    )
    if summary.get("barton_peak_shear_stress_pa") is not None:
        typer.echo(
            f"Barton JRC-JCS peak at that sigma_n: "
            f"{summary['barton_peak_shear_stress_pa'] / 1e6:.4g} MPa "
            f"(measured {summary['barton_difference_percent']:+.1f}%)"
        )
    typer.echo(f"report: {out / 'report.html'}")


def shear(
    config: Annotated[
        Path, typer.Argument(help="TOML config of the direct shear test (see examples/)")
    ],
    out: Annotated[Path, typer.Option("--out", help="run folder to write (docs/results.md)")],
    normal_stress: Annotated[
        str | None,
        typer.Option(help="several normal stresses, e.g. 0.4,1,2MPa: one run each + envelope"),
    ] = None,
    k_cns: Annotated[
        str | None, typer.Option(help="several CNS stiffnesses, e.g. 0.5,1,1.5GPa/m")
    ] = None,
    scheduler: Annotated[
        str | None, typer.Option(help="address of a running Dask scheduler (default: local)")
    ] = None,
    scheduler_timeout: Annotated[
        float, typer.Option(help="seconds to wait for --scheduler to answer before giving up")
    ] = SCHEDULER_TIMEOUT_S,
    workers: Annotated[
        int | None, typer.Option(help="local Dask workers (default: cores / threads, one per run)")
    ] = None,
    overwrite: Annotated[
        bool,
        typer.Option(
            help="replace an existing run folder (a sweep: redo every run; without it a sweep"
            " run again continues where it stopped)"
        ),
    ] = False,
    threads: Annotated[
        int | None, typer.Option(help="engine threads per run, 1-256 (default: the config's)")
    ] = None,
    force: Annotated[bool, typer.Option(help=FORCE_HELP)] = False,
    quiet: Annotated[bool, typer.Option(help="no progress lines")] = False,
) -> None:
    """Run a direct shear test, or one per value of --normal-stress / --k-cns (SHEAR_HELP)."""
    from jointlab.config import load_config
    from jointlab.lab.shear.config import ShearConfig

    cfg = with_threads(load_config(config, ShearConfig), threads)
    base = config.resolve().parent
    preflight(cfg, force=force, base_dir=base)
    if normal_stress is None and k_cns is None:
        from jointlab.lab.shear.run import run_shear

        with no_partial_folder(out):
            summary = run_shear(
                cfg, out, overwrite=overwrite, progress=False if quiet else None, base_dir=base
            )
        _print(summary, out)
        return
    from jointlab.lab.shear.envelope import run_envelope

    stresses = parse_list(normal_stress, "stress") if normal_stress else None
    if stresses is not None and min(stresses) <= 0:
        raise JointlabError(f"--normal-stress: every value must be > 0, got {normal_stress}")
    ks = parse_list(k_cns, "stiffness_per_area") if k_cns else None
    if ks is not None and min(ks) < 0:
        raise JointlabError(f"--k-cns: every value must be >= 0, got {k_cns}")
    if workers is not None and workers < 1:
        raise JointlabError(f"--workers: at least one, got {workers}")
    summary = run_envelope(
        cfg,
        out,
        stresses=stresses,
        k_cns=ks,
        scheduler=scheduler,
        scheduler_timeout=scheduler_timeout,
        workers=workers,
        overwrite=overwrite,
        base_dir=base,
    )
    _print_envelope(summary, out)
    if summary["failed"]:
        raise typer.Exit(1)


def _print_envelope(summary: dict, out: Path) -> None:
    done = list(summary["done"].values())
    how = ", ".join(f"{done.count(k)} {k}" for k in ("ran", "resumed", "kept") if k in done)
    typer.echo(
        f"{summary['succeeded']} of {summary['runs']} runs finished" + (f" ({how})" if how else "")
    )
    for name, err in summary["failed"].items():
        typer.echo(f"failed: {name}: {err}", err=True)
    if not summary["envelope_runs"]:
        typer.echo("no envelope: no run finished", err=True)
        return
    stresses = ", ".join(f"{s / 1e6:g}" for s in summary["envelope_normal_stresses_pa"])
    typer.echo(f"envelope of {len(summary['envelope_runs'])} runs at {stresses} MPa")
    if "mohr_coulomb_friction_angle_deg" in summary:
        typer.echo(
            f"Mohr-Coulomb: c = {summary['mohr_coulomb_cohesion_pa'] / 1e6:.4g} MPa, "
            f"phi = {summary['mohr_coulomb_friction_angle_deg']:.3g} deg"
        )
    typer.echo(f"report: {out / 'envelope' / 'report.html'}")


def resume(
    folder: Annotated[Path, typer.Argument(help="run folder of a killed shear run")],
    quiet: Annotated[bool, typer.Option(help="no progress lines")] = False,
) -> None:
    """Continue a killed shear run (RESUME_HELP)."""
    from jointlab.lab.shear.run import resume_shear

    _print(resume_shear(folder, progress=False if quiet else None), folder)


def demo(
    out: Annotated[Path, typer.Option("--out", help="run folder to write")] = Path("jointlab-demo"),
    overwrite: Annotated[bool, typer.Option(help="replace an existing run folder")] = True,
    quiet: Annotated[bool, typer.Option(help="no progress lines")] = False,
) -> None:
    """Run the built-in demo (DEMO_HELP)."""
    from jointlab.config import load_config
    from jointlab.lab.shear.config import ShearConfig
    from jointlab.lab.shear.run import run_shear

    cfg = load_config(DEMO_CONFIG, ShearConfig)
    typer.echo(f"jointlab demo: {DEMO_CONFIG.name} into {out}")
    with no_partial_folder(out):
        summary = run_shear(cfg, out, overwrite=overwrite, progress=False if quiet else None)
    _print(summary, out)


# The commands' --help texts: what each does in a sentence, then where its examples and docs are.
SHEAR_HELP = (
    "Direct shear of a jointed specimen in a shear box, under constant normal load (CNL) or "
    "constant normal stiffness (CNS, with normal.k_cns): shear stress, dilation and cracks "
    "against shear displacement, beside Barton's JRC-JCS and Patton's strengths.\n\n"
    "With several normal stresses or stiffnesses, the same command run again over the same "
    "--out continues the sweep: unfinished runs resume from their checkpoints, finished ones are "
    "kept, and the envelope is rebuilt. Exit code 1 when any run failed (each listed on "
    "stderr).\n\n"
    "Examples: examples/*_shear.toml, each naming the study it reproduces and its full size; "
    "'jointlab demo' runs a small one. Docs: docs/shear.md; the run folder: docs/results.md; "
    "errors and progress: docs/cli.md."
)
RESUME_HELP = (
    "Continue a killed or interrupted shear run from its last checkpoint, to the history an "
    "uninterrupted run writes.\n\nDocs: docs/shear.md, 'Checkpoints and resume'."
)
DEMO_HELP = (
    "The built-in demo: a direct shear test of a JRC 16.8 gypsum joint under CNL at 1 MPa.\n\n"
    "After 'Exploring micromechanical behaviors of soft rock joints through physical and DEM "
    "modeling' (docs/references.md), at reduced size: a 40 x 28 mm box of about 4,200 discs "
    "with a PHV profile of JRC 16.8, sheared by 1.5 mm in about 300,000 time steps on 2 engine "
    "threads, and compared with Barton's JRC-JCS peak (JCS 4.42 MPa, phi_b 37.5 deg). Its "
    "config is python/jointlab/data/demo_shear.toml; examples/gypsum_jrc16.8_shear.toml is the "
    "full set-up. Docs: docs/shear.md."
)


def register(app: typer.Typer) -> None:
    app.command("shear", help=SHEAR_HELP)(shear)
    app.command("resume", help=RESUME_HELP)(resume)
    app.command("demo", help=DEMO_HELP)(demo)
