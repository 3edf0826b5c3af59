"""`jointlab validate --out DIR [--quick]`: the verification and validation suite."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer


def validate(
    out: Annotated[Path, typer.Option("--out", help="folder to write")] = Path("jointlab-validate"),
    quick: Annotated[
        bool, typer.Option(help="the quick set: 7 small runs, ~20 x 12 mm boxes")
    ] = False,
    threads: Annotated[int, typer.Option(help="engine threads per run")] = 1,
    quiet: Annotated[bool, typer.Option(help="no progress bar within a run")] = False,
) -> None:
    """Check the physics with the default settings: planar sliding, Patton and dilation of
    saw-tooth joints, CNS, a dilation angle, joint closure, the soft gypsum joint against the
    lab and Barton (docs/validation.md lists every case and its source).

    Writes DIR/cases.csv (one row per case: measured, expected, tolerance, source, pass),
    DIR/summary.json and DIR/report.html; runs finished by an earlier call into the same folder
    are reused. Exits 1 when a case fails.
    """
    from jointlab.validate import run_validation

    s = run_validation(
        out, quick=quick, threads=threads, progress=False if quiet else None, echo=typer.echo
    )
    typer.echo(f"{s['passed']} of {s['cases']} cases pass ({s['set']} set)")
    typer.echo(f"report: {out / 'report.html'}")
    if s["failed"]:
        raise typer.Exit(1)


def register(app: typer.Typer) -> None:
    app.command("validate")(validate)
