"""Several direct shear runs in parallel and their strength envelope.

Each normal stress (or k_cns) is one run folder under ``out``; they run through Dask
distributed, on a local cluster by default or on an existing one (``scheduler``). A run that
fails is recorded with its error and does not stop the others. ``out/envelope`` then holds the
peak and residual strengths against normal stress, the Mohr-Coulomb fit of the peaks
(theory.mohr_coulomb) and the Barton curve (theory.barton) where JRC and JCS are known.

A sweep picks up where it stopped: each task continues its own folder (:func:`continue_run`),
so the same command run again over the same ``out`` (after a Ctrl-C, a crash, a killed worker)
resumes the unfinished runs from their checkpoints, keeps the finished ones, starts again the
ones that stopped before their first checkpoint, and rebuilds the envelope from all of them.
A task that Dask re-runs on another worker after its first worker died does the same. Only
``overwrite`` redoes everything.
"""

from __future__ import annotations

import traceback
from pathlib import Path

import numpy as np

from jointlab.lab.shear.cluster import SCHEDULER_TIMEOUT_S, cores, first_line, open_client
from jointlab.lab.shear.config import ShearConfig
from jointlab.results import plots
from jointlab.results.checkpoint import checkpoint_files
from jointlab.results.report import write_report
from jointlab.results.store import RunFolder
from jointlab.theory.barton import barton_peak_shear_strength
from jointlab.theory.mohr_coulomb import fit_mohr_coulomb


def variants(
    cfg: ShearConfig, stresses: list[float] | None, k_cns: list[float] | None
) -> dict[str, ShearConfig]:
    """One config per normal stress and per k_cns (all combinations), named by folder."""
    ss = stresses or [cfg.normal.stress]
    ks = k_cns or ([cfg.normal.k_cns] if cfg.normal.k_cns is not None else [None])
    out = {}
    for s in ss:
        for k in ks:
            name = f"sn_{s / 1e6:g}MPa" + ("" if k is None else f"_kcns_{k / 1e9:g}GPa_m")
            # JSON mode writes angles with their unit ("0.52 rad"); a plain dump would give bare
            # radians, which validate again as degrees.
            data = cfg.model_dump(mode="json")
            data["normal"] |= {"stress": s, "k_cns": k}
            out[name] = ShearConfig.model_validate(data)
    return out


def continue_run(cfg: ShearConfig, folder, *, base_dir=None) -> tuple[str, dict]:
    """Bring run folder ``folder`` to a finished run of ``cfg``: (what was done, summary).

    - empty or absent: run it ("ran");
    - a checkpoint: resume it ("resumed"), the config checked against the one it started with;
    - finished (summary.json, no checkpoint): keep it ("kept"), after the same check;
    - a run folder that stopped before its first checkpoint: start it again ("ran").

    A folder whose run started with another config is refused (ResumeRefused): only
    ``--overwrite`` may replace a finished or half-done run by another one."""
    from jointlab.lab.shear.run import run_shear

    root = Path(folder)
    if not root.exists() or not any(root.iterdir()):
        return "ran", run_shear(cfg, root, progress=False, base_dir=base_dir)
    if checkpoint_files(root):
        return "resumed", run_shear(cfg, root, progress=False, base_dir=base_dir, resume=True)
    if (root / "summary.json").exists():
        finished = RunFolder(root, resume=True)
        finished.begin(cfg)  # refuses a config other than the one it ran with
        return "kept", finished.read_json("summary.json")
    return "ran", run_shear(cfg, root, progress=False, base_dir=base_dir, overwrite=True)


def _one(cfg: ShearConfig, folder: str, base_dir) -> dict:
    """Run in a Dask worker; errors come back as data so one failure loses nothing else."""
    try:
        done, summary = continue_run(cfg, folder, base_dir=base_dir)
        return {"ok": True, "done": done, "summary": summary}
    except Exception as e:  # noqa: BLE001 - any failure is reported, never lost
        return {"ok": False, "error": first_line(e), "trace": traceback.format_exc()}


def run_envelope(
    cfg: ShearConfig,
    out,
    *,
    stresses: list[float] | None = None,
    k_cns: list[float] | None = None,
    scheduler: str | None = None,
    scheduler_timeout: float = SCHEDULER_TIMEOUT_S,
    workers: int | None = None,
    overwrite: bool = False,
    base_dir: Path | None = None,
    processes: bool = True,
) -> dict:
    """Run (or continue, see :func:`continue_run`) every variant through Dask and write
    ``out/envelope``. Returns its summary."""
    from dask.distributed import as_completed

    runs = variants(cfg, stresses, k_cns)
    root = Path(out)
    # The scheduler first: a wrong address is refused before anything is written.
    n = workers or max(1, min(len(runs), cores() // max(cfg.threads, 1)))
    client, cluster = open_client(scheduler, scheduler_timeout, n, processes)
    results: dict[str, dict] = {}
    try:
        root.mkdir(parents=True, exist_ok=True)
        if overwrite:
            for name in runs:  # cleared here, not in the task: a retried task must resume
                if (root / name).exists():
                    RunFolder(root / name, overwrite=True)
        futures = {
            client.submit(_one, c, str(root / name), base_dir, pure=False): name
            for name, c in runs.items()
        }
        for fut in as_completed(futures):
            name = futures[fut]
            try:
                results[name] = fut.result()
            except Exception as e:  # noqa: BLE001 - a task whose workers all died
                results[name] = {"ok": False, "error": first_line(e)}
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return write_envelope(root / "envelope", cfg, runs, results)


def write_envelope(folder: Path, cfg, runs: dict, results: dict) -> dict:
    """``folder`` (rebuilt each time: it is derived from the runs) from the runs that finished;
    its summary says which runs it holds and why the others are missing. With no run finished
    it holds config.toml and that summary only."""
    run = RunFolder(folder, overwrite=True)
    run.write_config(cfg)
    names = [n for n in runs if results.get(n, {}).get("ok")]
    failed = {n: results.get(n, {}).get("error", "not run") for n in runs if n not in names}
    summary: dict = {
        "runs": len(runs),
        "succeeded": len(names),
        "failed": failed,
        # What each finished run took this time: "ran", "resumed" (from its checkpoint) or
        # "kept" (finished before).
        "done": {n: results[n].get("done", "ran") for n in names},
    }
    if not names:
        summary |= {"envelope_runs": [], "envelope_normal_stresses_pa": []}
        run.write_summary(summary)
        return summary
    # Each point at the normal stress the joint carried there (the peak's, the residual's):
    # under CNS it is not sigma_n0, which is kept beside (the run's order: by sigma_n0).
    keys = (
        "peak_shear_stress_pa",
        "normal_stress_at_peak_pa",
        "residual_shear_stress_pa",
        "residual_normal_stress_pa",
    )
    rows = sorted(
        (runs[n].normal.stress, runs[n].normal.k_cns or 0.0, n)
        + tuple(results[n]["summary"][k] for k in keys)
        for n in names
    )
    sn0 = np.array([r[0] for r in rows])
    peak, sn, res, sn_res = (np.array([r[3 + i] for r in rows]) for i in range(4))
    run.write_table(
        "envelope",
        {
            "normal_stress_set_pa": sn0,
            "k_cns_pa_per_m": np.array([r[1] for r in rows]),
            "normal_stress_at_peak_pa": sn,
            "peak_shear_stress_pa": peak,
            "residual_normal_stress_pa": sn_res,
            "residual_shear_stress_pa": res,
            "run": np.array([r[2] for r in rows]),
        },
    )
    # The envelope's own rows, in its order: how many runs it holds and at which stresses.
    summary |= {"envelope_runs": [r[2] for r in rows], "envelope_normal_stresses_pa": sn0.tolist()}
    series = {"peak (DEM)": (sn, peak), "residual (DEM)": (sn_res, res)}
    if np.ptp(sn) > 0:
        fit = fit_mohr_coulomb(sn, peak)
        summary |= {
            "mohr_coulomb_cohesion_pa": fit.cohesion,
            "mohr_coulomb_friction_angle_deg": fit.friction_angle_deg,
            "mohr_coulomb_r2": fit.r_squared,
        }
        grid = np.linspace(0.0, 1.1 * sn.max(), 100)
        # The fitted line as it is (a negative cohesion included: it says the peaks curve).
        series["Mohr-Coulomb fit"] = (grid, fit.cohesion + grid * fit.friction_coefficient)
    first = results[names[0]]["summary"]
    if first.get("jrc") is not None and first.get("jcs_pa") is not None:
        grid = np.linspace(0.05 * sn.max(), 1.1 * sn.max(), 100)
        barton = barton_peak_shear_strength(
            grid, jrc=first["jrc"], jcs=first["jcs_pa"], phi_b_deg=first["phi_b_deg"]
        )
        series["Barton (JRC-JCS)"] = (grid, barton)
        summary["barton_peak_shear_stress_pa"] = barton_peak_shear_strength(
            sn, jrc=first["jrc"], jcs=first["jcs_pa"], phi_b_deg=first["phi_b_deg"]
        ).tolist()
    run.write_summary(summary)
    plots.curves(
        run.path("envelope.png"),
        None,
        series,
        xlabel="normal stress",
        ylabel="shear strength",
        xunit="MPa",
    )
    figs = [("Peak and residual shear strength against normal stress", "envelope.png")]
    write_report(
        run,
        "Shear strength envelope",
        summary,
        cfg,
        figures=figs,
        tables=[("Envelope", "envelope.csv")],
    )
    return summary
