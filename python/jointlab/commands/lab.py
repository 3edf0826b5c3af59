"""`jointlab ucs | brazilian | tension | biaxial | closure CONFIG --out DIR`: the rock calibration
tests and the joint closure test."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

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


def _make(name: str):
    module, cls, fn, keys = TESTS[name]

    def command(
        config: Annotated[Path, typer.Argument(help="TOML config of the test")],
        out: Annotated[Path, typer.Option("--out", help="run folder to write")],
        overwrite: Annotated[bool, typer.Option(help="replace an existing run folder")] = False,
        threads: Annotated[
            int | None, typer.Option(help="engine threads (overrides the config)")
        ] = None,
        quiet: Annotated[bool, typer.Option(help="no progress line")] = False,
    ) -> None:
        import importlib

        from jointlab.config import load_config

        mod = importlib.import_module(module)
        cfg = load_config(config, getattr(mod, cls))
        if threads is not None:
            cfg = cfg.model_copy(update={"threads": threads})
        extra = {"base_dir": Path(config).resolve().parent} if name in BASE_DIR else {}
        summary = getattr(mod, fn)(
            cfg, out, overwrite=overwrite, progress=False if quiet else None, **extra
        )
        for key, unit in keys:
            if key in summary:
                typer.echo(f"{key}: {summary[key] * SCALE[unit]:.4g} {unit}".rstrip())
        typer.echo(f"report: {Path(out) / 'report.html'}")

    command.__doc__ = f"Run the {name} test described by CONFIG into the run folder --out."
    return command


def register(app: typer.Typer) -> None:
    for name in TESTS:
        app.command(name)(_make(name))
