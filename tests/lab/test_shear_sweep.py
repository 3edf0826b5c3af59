"""A sweep (`jointlab shear --normal-stress ...`) picks up where it stopped: run again over the
same folder it resumes unfinished runs from their checkpoints, keeps finished ones, starts
again the ones that stopped before a checkpoint and rebuilds the envelope; a run that fails
makes the command exit 1 and is named on one line; a wrong scheduler address fails in seconds.

The fast tier drives the re-run logic on the small box in this process (threads of an
in-process Dask cluster); the validation tier runs a real scheduler and two workers on
loopback, kills a worker mid-run and checks that the retried task resumed its folder."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import tomli_w
from shear_configs import SMALL, config

from jointlab.cli import main
from jointlab.lab.shear import results as shear_results
from jointlab.lab.shear import run as shear_mod
from jointlab.lab.shear.envelope import continue_run, run_envelope, variants
from jointlab.lab.shear.run import run_shear
from jointlab.results import RunFolder

STRESSES = [0.5e6, 1e6]
SHORT = {"displacement": "0.02 mm", "circles": 0, "checkpoint_seconds": 0.2}


def short_config(**shearing):
    return config(specimen=SMALL, shearing={**SHORT, **shearing})


def config_file(tmp_path: Path, cfg) -> Path:
    path = tmp_path / "shear.toml"
    path.write_text(tomli_w.dumps(json.loads(cfg.model_dump_json(exclude_none=True))))
    return path


class Killed(BaseException):
    """Stands for SIGKILL: nothing after it runs, not even the except clauses of the run."""


def kill_midway(monkeypatch, cfg, folder: Path, rows: int) -> None:
    """Run ``cfg`` into ``folder`` and stop it dead after ``rows`` samples."""
    seen = {"n": 0}
    real_row = shear_mod.ShearLoop.row

    def dying_row(self):
        seen["n"] += 1
        if seen["n"] > rows:
            raise Killed
        return real_row(self)

    with monkeypatch.context() as m:
        m.setattr(shear_mod.ShearLoop, "row", dying_row)
        with pytest.raises(Killed):
            run_shear(cfg, folder, progress=False)
    assert (folder / "checkpoint" / "state.json").exists()


def test_a_sweep_run_again_resumes_keeps_and_restarts(tmp_path, monkeypatch, capsys):
    from dask.distributed import LocalCluster

    # The figures (~3 s a run on this machine, most of such a short run) are not what is
    # tested here: test_shear.py checks them.
    monkeypatch.setattr(shear_results, "figures", lambda *args: [])
    cfg = short_config()
    runs = variants(cfg, STRESSES, None)
    straight = run_shear(runs["sn_1MPa"], tmp_path / "straight", progress=False)
    sweep = tmp_path / "sweep"
    # sn_1MPa killed past a checkpoint; sn_0.5MPa stopped before its first one (its folder has
    # only config.toml and provenance.json, as after a kill during genesis)
    kill_midway(
        monkeypatch,
        runs["sn_1MPa"],
        sweep / "sn_1MPa",
        rows=straight["steps"] // cfg.shearing.sample_every // 2,
    )
    RunFolder(sweep / "sn_0.5MPa").begin(runs["sn_0.5MPa"])

    with LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster:
        summary = run_envelope(cfg, sweep, stresses=STRESSES, scheduler=cluster.scheduler_address)
        assert summary["failed"] == {}
        assert summary["done"] == {"sn_0.5MPa": "ran", "sn_1MPa": "resumed"}
        assert summary["envelope_runs"] == ["sn_0.5MPa", "sn_1MPa"]
        assert summary["envelope_normal_stresses_pa"] == STRESSES
        assert (sweep / "sn_1MPa" / "history.csv").read_bytes() == (
            tmp_path / "straight" / "history.csv"
        ).read_bytes()
        env = pd.read_csv(sweep / "envelope" / "envelope.csv")
        assert list(env.run) == ["sn_0.5MPa", "sn_1MPa"]

        # The same command again: nothing to run, both kept, the envelope rebuilt the same.
        before = (sweep / "envelope" / "envelope.csv").read_bytes()
        cfg_path = config_file(tmp_path, cfg)
        argv = ["shear", str(cfg_path), "--out", str(sweep), "--normal-stress", "0.5,1MPa"]
        with pytest.raises(SystemExit) as e:
            main([*argv, "--scheduler", cluster.scheduler_address])
        assert e.value.code in (0, None)
        out = capsys.readouterr().out
        assert "2 of 2 runs finished (2 kept)" in out
        assert "envelope of 2 runs at 0.5, 1 MPa" in out
        assert (sweep / "envelope" / "envelope.csv").read_bytes() == before

        # Another config over the same folders: each run is refused (never mislabelled), the
        # command says which and why, one line each, and exits 1.
        changed = config_file(tmp_path, short_config(displacement="0.06 mm"))
        with pytest.raises(SystemExit) as e:
            main(["shear", str(changed), *argv[2:], "--scheduler", cluster.scheduler_address])
        assert e.value.code == 1
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 3, err
        for line, name in zip(err, ["sn_0.5MPa", "sn_1MPa"], strict=False):
            assert line.startswith(f"failed: {name}: ResumeRefused: cannot continue")
            assert "shearing.displacement: 2e-05 -> 6e-05" in line
        assert err[2] == "no envelope: no run finished"


def test_a_folder_of_another_config_is_refused(tmp_path):
    cfg = short_config()
    folder = tmp_path / "sn_1MPa"
    RunFolder(folder).begin(cfg)
    (folder / "summary.json").write_text("{}")
    other = short_config(displacement="0.07 mm")
    with pytest.raises(Exception, match=r"shearing.displacement: 2e-05 -> 7"):
        continue_run(other, folder)
    # a folder that is not a run folder is never overwritten
    stranger = tmp_path / "stranger"
    stranger.mkdir()
    (stranger / "notes.txt").write_text("mine")
    with pytest.raises(Exception, match="does not look like a jointlab run folder"):
        continue_run(cfg, stranger)
    assert (stranger / "notes.txt").read_text() == "mine"


@pytest.mark.parametrize(
    ("address", "says"),
    [("tcp://127.0.0.1:1", "no Dask scheduler answered within 1 s"), ("not-an-address", "not a")],
)
def test_a_bad_scheduler_address_fails_in_seconds(tmp_path, capsys, address, says):
    cfg_path = config_file(tmp_path, short_config())
    out = tmp_path / "sweep"
    argv = ["shear", str(cfg_path), "--out", str(out), "--normal-stress", "0.5,1MPa"]
    t0 = time.monotonic()
    with pytest.raises(SystemExit) as e:
        main([*argv, "--scheduler", address, "--scheduler-timeout", "1"])
    assert time.monotonic() - t0 < 5
    assert e.value.code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("error: --scheduler"), err
    assert says in err and "Traceback" not in err
    assert not out.exists()  # refused before anything was written


def test_the_scheduler_timeout_must_be_positive(tmp_path, capsys):
    cfg_path = config_file(tmp_path, short_config())
    argv = ["shear", str(cfg_path), "--out", str(tmp_path / "o"), "--normal-stress", "1,2MPa"]
    with pytest.raises(SystemExit) as e:
        main([*argv, "--scheduler", "tcp://127.0.0.1:1", "--scheduler-timeout", "0"])
    assert e.value.code == 2
    assert "--scheduler-timeout" in capsys.readouterr().err


# -- a real scheduler and workers on loopback ---------------------------------------------------


def _env() -> dict:
    env = dict(os.environ)
    python = str(Path(__file__).resolve().parents[2] / "python")
    env["PYTHONPATH"] = os.pathsep.join([python, env.get("PYTHONPATH", "")])
    return env


def _start(args: list[str], log: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", *args],
        stdout=log.open("w"),
        stderr=subprocess.STDOUT,
        env=_env(),
        start_new_session=True,
    )


def _wait_for(what, check, timeout: float = 60.0, every: float = 0.05):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        value = check()
        if value:
            return value
        time.sleep(every)
    raise AssertionError(f"timed out waiting for {what}")


def _state_step(folder: Path) -> int:
    try:
        doc = json.loads((folder / "checkpoint" / "state.json").read_text())
    except (OSError, ValueError):
        return 0
    return int(doc["state"].get("steps", 0))


@pytest.mark.validation
def test_a_killed_worker_and_a_rerun_finish_every_stress(tmp_path):
    """Two workers (one thread each) on a scheduler on loopback, two stresses: the worker
    running sn_1MPa is killed after its first mid-shear checkpoint; the scheduler gives the
    task to the other worker, which resumes its folder. The same command again keeps both. The
    histories are those of uninterrupted runs, bit for bit."""
    shearing = {"displacement": "0.2 mm", "checkpoint_seconds": 0.2}
    cfg = short_config(**shearing)
    runs = variants(cfg, STRESSES, None)
    cfg_path = config_file(tmp_path, cfg)
    sweep = tmp_path / "sweep"
    sched_file = tmp_path / "scheduler.json"
    procs: list[subprocess.Popen] = []
    try:
        procs.append(
            _start(
                ["distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", "0"]
                + ["--no-dashboard", "--scheduler-file", str(sched_file)],
                tmp_path / "scheduler.log",
            )
        )
        address = _wait_for("the scheduler", lambda: sched_file.exists() and sched_file.read_text())
        address = json.loads(address)["address"]
        worker_args = ["distributed.cli.dask_worker", address, "--nthreads", "1"]
        worker_args += ["--no-nanny", "--no-dashboard", "--host", "127.0.0.1"]
        workers = [_start(worker_args, tmp_path / f"worker{i}.log") for i in range(2)]
        procs += workers
        argv = ["jointlab.cli", "shear", str(cfg_path), "--out", str(sweep)]
        argv += ["--normal-stress", "0.5,1MPa", "--scheduler", address, "--quiet"]
        command = _start(argv, tmp_path / "command.log")
        procs.append(command)
        # Kill the worker that holds sn_1MPa once that run has checkpointed mid-shear.
        _wait_for("a mid-shear checkpoint", lambda: _state_step(sweep / "sn_1MPa") > 0, 120)
        victim = _wait_for("the worker of sn_1MPa", lambda: _holder(workers, sweep / "sn_1MPa"))
        os.kill(victim.pid, signal.SIGKILL)
        assert command.wait(timeout=240) == 0, (tmp_path / "command.log").read_text()
        log = (tmp_path / "command.log").read_text()
        assert "2 of 2 runs finished" in log and "resumed" in log, log
        # The same command again: both kept.
        again = _start(argv, tmp_path / "again.log")
        procs.append(again)
        assert again.wait(timeout=120) == 0
        assert "2 of 2 runs finished (2 kept)" in (tmp_path / "again.log").read_text()
    finally:
        for p in procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
    summary = json.loads((sweep / "envelope" / "summary.json").read_text())
    assert summary["envelope_runs"] == ["sn_0.5MPa", "sn_1MPa"]
    for name, c in runs.items():
        run_shear(c, tmp_path / "straight" / name, progress=False)
        a = (tmp_path / "straight" / name / "history.csv").read_bytes()
        assert (sweep / name / "history.csv").read_bytes() == a, name


def _holder(workers: list[subprocess.Popen], folder: Path):
    """The worker process whose run writes ``folder`` (the one with that folder's history
    open)."""
    target = str((folder / "history.csv").resolve())
    for w in workers:
        fds = Path(f"/proc/{w.pid}/fd")
        try:
            if any(os.readlink(fd) == target for fd in fds.iterdir()):
                return w
        except OSError:
            continue
    return None
