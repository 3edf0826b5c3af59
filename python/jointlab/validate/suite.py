"""Run the validation cases into a folder: runs/<run>/ (each a normal run folder), cases.csv
(one row per case), summary.json and report.html.

A run whose folder already holds a finished run of the same config (``validate.json`` beside
its summary) is reused, so an interrupted suite picks up where it stopped; any other folder
content there is replaced.
"""

from __future__ import annotations

import json
import shutil
import time
from pathlib import Path

import pandas as pd

import jointlab.validate.cases as c
import jointlab.validate.runs as r
from jointlab import __version__
from jointlab.errors import JointlabError
from jointlab.results.files import atomic_write, to_plain
from jointlab.validate.report import write_validation_report

MARK = "validate.json"


class ValidationError(JointlabError):
    """A validation folder that cannot be used."""


def _fingerprint(run: r.LabRun) -> dict:
    return {"test": run.test, "config": to_plain(run.config.model_dump(mode="json"))}


def _finished(folder: Path, run: r.LabRun) -> bool:
    mark = folder / MARK
    if not (mark.is_file() and (folder / "summary.json").is_file()):
        return False
    try:
        return json.loads(mark.read_text(encoding="utf-8")) == _fingerprint(run)
    except (OSError, ValueError):
        return False


def _run(run: r.LabRun, folder: Path, threads: int, progress: bool | None) -> None:
    cfg = run.config.model_copy(update={"threads": threads})
    if run.test == "shear":
        from jointlab.lab.shear.run import run_shear

        run_shear(cfg, folder, overwrite=True, progress=progress)
    elif run.test == "closure":
        from jointlab.lab.closure.run import run_closure

        run_closure(cfg, folder, overwrite=True, progress=progress)
    else:
        raise ValueError(f"unknown test {run.test!r}")
    atomic_write(folder / MARK, json.dumps(_fingerprint(run), indent=1))


def _result(folder: Path) -> c.Result:
    summary = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
    return c.Result(pd.read_csv(folder / "history.csv"), summary)


def run_validation(
    out: str | Path,
    *,
    quick: bool = False,
    threads: int = 1,
    progress: bool | None = None,
    echo=print,
) -> dict:
    """Run the quick or the full set into ``out`` and return the summary (counts, time)."""
    if threads < 1:
        raise ValidationError(f"threads must be at least 1, got {threads}")
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ValidationError(f"--out {out} is a file, not a folder")
    size = "quick" if quick else "full"
    lab, checks = c.all_cases(size, quick=quick)
    (out / "runs").mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    results: c.Results = {}
    seconds: dict[str, float] = {}
    for k, run in enumerate(lab, 1):
        folder = out / "runs" / run.name
        if _finished(folder, run):
            echo(f"[{k}/{len(lab)}] {run.name}: done before, reused")
        else:
            if folder.exists():
                shutil.rmtree(folder)
            echo(f"[{k}/{len(lab)}] {run.name} ...")
            t = time.perf_counter()
            _run(run, folder, threads, progress)
            seconds[run.name] = time.perf_counter() - t
            echo(f"[{k}/{len(lab)}] {run.name}: {seconds[run.name]:.0f} s")
        results[run.name] = _result(folder)
    rows = []
    for check in checks:
        value, expected = check.value(results), check.expected_value(results)
        rows.append(
            {
                "case": check.case,
                "group": check.group,
                "run": check.run,
                "measured": value,
                "expected": expected,
                "rule": check.rule,
                "tolerance": check.tolerance,
                "passed": check.passed(value, expected),
                "source": check.source,
            }
        )
    table = pd.DataFrame(rows)
    atomic_write(out / "cases.csv", table.to_csv(index=False))
    passed = int(table.passed.sum())
    summary = {
        "set": size,
        "cases": len(table),
        "passed": passed,
        "failed": len(table) - passed,
        "runs": len(lab),
        "runs_reused": len(lab) - len(seconds),
        "wall_seconds": time.perf_counter() - t0,
        "run_seconds": seconds,
        "threads": threads,
        "jointlab_version": __version__,
    }
    atomic_write(out / "summary.json", json.dumps(to_plain(summary), indent=1))
    write_validation_report(out, table, summary, lab, results)
    return summary
