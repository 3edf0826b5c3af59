"""`jointlab ucs | brazilian | tension | biaxial | closure CONFIG --out DIR`: the rock calibration
tests and the joint closure test."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from jointlab.commands.checks import FORCE_HELP, no_partial_folder, preflight, with_threads

# command: (module, config class, run function, summary keys to print with their unit); a run
# function listed in BASE_DIR also gets the config file's folder (for the files it names).
TESTS = {
    "ucs": (
        "jointlab.lab.platen.ucs",
        "UCSConfig",
        "run_ucs",
        [("ucs_pa", "MPa"), ("young_modulus_pa", "GPa"), ("poisson_ratio", "")],
    ),
    "brazilian": (
        "jointlab.lab.platen.brazilian",
        "BrazilianConfig",
        "run_brazilian",
        [("tensile_strength_pa", "MPa")],
    ),
    "tension": (
        "jointlab.lab.platen.tension",
        "TensionConfig",
        "run_tension",
        [("tensile_strength_pa", "MPa")],
    ),
    "biaxial": (
        "jointlab.lab.platen.biaxial",
        "BiaxialConfig",
        "run_biaxial",
        [("cohesion_pa", "MPa"), ("friction_angle_deg", "deg")],
    ),
    "closure": (
        "jointlab.lab.closure.run",
        "ClosureConfig",
        "run_closure",
        [
            ("max_joint_normal_stress_pa", "MPa"),
            ("max_closure_m", "mm"),
            ("initial_normal_stiffness_pa_per_m", "GPa/m"),
            ("bb_fit_kini_pa_per_m", "GPa/m"),
            ("bb_fit_vm_m", "mm"),
        ],
    ),
}
BASE_DIR = {"closure"}
SCALE = {"MPa": 1e-6, "GPa": 1e-9, "GPa/m": 1e-9, "mm": 1e3, "deg": 1.0, "": 1.0}
# What each test is, in a sentence, and where its example configs and its docs are.
ABOUT = {
    "ucs": (
        "Uniaxial compression of a bonded-particle specimen between frictionless platens "
        "(after Potyondy & Cundall 2004): UCS, Young's modulus, Poisson's ratio.",
        "examples/ucs_quick.toml (seconds), examples/gypsum_ucs.toml, "
        "examples/mortar34mpa_ucs.toml",
    ),
    "brazilian": (
        "Brazilian test (ISRM 1978): a disc specimen split between two flat platens; the "
        "indirect tensile strength 2 F / (pi D t).",
        "examples/gypsum_brazilian.toml, examples/mortar19mpa_brazilian.toml",
    ),
    "tension": (
        "Direct tension: a rectangular specimen gripped at both ends and pulled apart; the "
        "tensile strength.",
        "none of its own; the specimen and material tables of a UCS example such as "
        "examples/ucs_quick.toml serve (docs/lab.md, 'Direct tension')",
    ),
    "biaxial": (
        "Biaxial compression of one specimen at each confining stress; the peaks and their "
        "Mohr-Coulomb cohesion and friction angle.",
        "none of its own; the specimen and material tables of a UCS example such as "
        "examples/ucs_quick.toml, with confining_stresses (docs/lab.md, 'Biaxial')",
    ),
    "closure": (
        "Normal closure of a jointed specimen loaded and unloaded between platens (the improved "
        "shear box genesis study's closure test): the joint's closure curve, its initial "
        "stiffness and a Barton-Bandis fit.",
        "examples/closure_quick.toml (seconds)",
    ),
}


def _make(name: str):
    module, cls, fn, keys = TESTS[name]

    def command(
        config: Annotated[Path, typer.Argument(help="TOML config of the test (see examples/)")],
        out: Annotated[Path, typer.Option("--out", help="run folder to write (docs/results.md)")],
        overwrite: Annotated[bool, typer.Option(help="replace an existing run folder")] = False,
        threads: Annotated[
            int | None, typer.Option(help="engine threads, 1-256 (default: the config's)")
        ] = None,
        force: Annotated[bool, typer.Option(help=FORCE_HELP)] = False,
        quiet: Annotated[bool, typer.Option(help="no progress lines")] = False,
    ) -> None:
        import importlib

        from jointlab.config import load_config

        mod = importlib.import_module(module)
        cfg = with_threads(load_config(config, getattr(mod, cls)), threads)
        base = Path(config).resolve().parent
        preflight(cfg, force=force, base_dir=base)
        extra = {"base_dir": base} if name in BASE_DIR else {}
        with no_partial_folder(out):
            summary = getattr(mod, fn)(
                cfg, out, overwrite=overwrite, progress=False if quiet else None, **extra
            )
        for key, unit in keys:
            if key in summary:
                typer.echo(f"{key}: {summary[key] * SCALE[unit]:.4g} {unit}".rstrip())
        typer.echo(f"report: {Path(out) / 'report.html'}")

    sentence, examples = ABOUT[name]
    command.__doc__ = (
        f"{sentence}\n\nRuns the test that CONFIG describes into the run folder --out. "
        f"Examples: {examples}. Docs: docs/lab.md; the run folder: docs/results.md."
    )
    return command


def register(app: typer.Typer) -> None:
    for name in TESTS:
        app.command(name)(_make(name))
