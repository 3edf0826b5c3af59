"""Checkpoints: a run killed after a checkpoint (and after writing rows and a snapshot past it)
resumes to exactly the history, snapshots and final state of a run that was never stopped."""

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from worlds_for_results import box_world

from jointlab.results import Checkpointer, ResultsError, RunFolder
from jointlab.results.vtk import read_pvd, read_vtp

BLOCKS = 12  # of 100 steps each
CHECKPOINT_AT = (4, 8)
SNAPSHOT_EVERY = 3


def drive(out: str, resume: bool = False, die_after: int | None = None) -> None:
    """A miniature lab test: the loop every lab procedure runs. ``die_after`` ends the process
    abruptly (no cleanup, no buffered output flushed), as a kill would."""
    run = RunFolder(out, resume=resume)
    run.begin({"test": "box", "blocks": BLOCKS}, seed=0, threads=1)
    ckpt = Checkpointer(run, every_seconds=1e9)  # saves only where forced, for a fixed schedule
    loaded = ckpt.load()
    if loaded is None:
        world, state = box_world(), {"block": 0, "peak_force_n_per_m": float("nan")}
    else:
        world, state = loaded
    hist = run.history(flush_seconds=0.0)  # every row on disk at once: the worst case to cut
    snaps = run.snapshots()
    while state["block"] < BLOCKS:
        world.cycle(100)
        state["block"] += 1
        f = float(world.wall_forces[2][1])
        state["peak_force_n_per_m"] = max(f, state["peak_force_n_per_m"] or -np.inf)
        hist.append({"step": world.step, "time_s": world.time, "top_force_n_per_m": f})
        if state["block"] % SNAPSHOT_EVERY == 0:
            snaps.write(world, world.time)
        if state["block"] in CHECKPOINT_AT:
            ckpt.maybe_save(world, state, force=True)
        if state["block"] == die_after:
            os._exit(9)
    hist.close()
    run.write_summary({"peak_force_n_per_m": state["peak_force_n_per_m"], "steps": world.step})
    run.write_json("final.json", {"checksum": world.state_checksum()})
    ckpt.clear()


def run_in_subprocess(out: Path, **kwargs) -> int:
    """drive(out, **kwargs) in a fresh Python, so a kill really loses the process."""
    here = str(Path(__file__).parent)
    code = (
        f"import sys; sys.path.insert(0, {here!r}); import test_results_checkpoint as t;"
        f" t.drive({str(out)!r}, **{kwargs!r})"
    )
    return subprocess.run([sys.executable, "-c", code], capture_output=True, timeout=60).returncode


def test_kill_and_resume_matches_uninterrupted(tmp_path):
    drive(str(tmp_path / "straight"))
    killed = tmp_path / "killed"
    assert run_in_subprocess(killed, die_after=6) == 9
    # The kill left rows 5-6 and snapshot 6 past the checkpoint at block 4 on disk.
    assert len(pd.read_csv(killed / "history.csv")) == 6
    state = json.loads((killed / "checkpoint" / "state.json").read_text())
    assert state["state"]["block"] == 4 and state["step"] == 400
    assert [p.name for p in (killed / "checkpoint").glob("*.ckpt")] == [state["world_file"]]
    assert len(read_pvd(killed / "particles.pvd")) == 2

    assert run_in_subprocess(killed, resume=True) == 0
    straight = tmp_path / "straight"
    assert (killed / "history.csv").read_bytes() == (straight / "history.csv").read_bytes()
    pd.testing.assert_frame_equal(
        pd.read_parquet(killed / "history.parquet"), pd.read_parquet(straight / "history.parquet")
    )
    assert json.loads((killed / "final.json").read_text()) == json.loads(
        (straight / "final.json").read_text()
    )
    assert (killed / "summary.json").read_text() == (straight / "summary.json").read_text()
    for kind in ("particles", "contacts", "cracks", "walls"):
        assert read_pvd(killed / f"{kind}.pvd") == read_pvd(straight / f"{kind}.pvd")
    for _, f in read_pvd(straight / "particles.pvd"):
        a, b = read_vtp(killed / f), read_vtp(straight / f)
        np.testing.assert_array_equal(a["points"], b["points"])
        np.testing.assert_array_equal(a["point_data"]["force"], b["point_data"]["force"])
    assert not (killed / "checkpoint").exists()  # cleared at the end
    prov = json.loads((killed / "provenance.json").read_text())
    assert prov["seed"] == 0


def test_resume_before_any_checkpoint_starts_over(tmp_path):
    out = tmp_path / "r"
    assert run_in_subprocess(out, die_after=2) == 9
    assert run_in_subprocess(out, resume=True) == 0
    drive(str(tmp_path / "straight"))
    assert (out / "history.csv").read_bytes() == (tmp_path / "straight/history.csv").read_bytes()


def test_checkpoint_files_stay_consistent(tmp_path):
    run = RunFolder(tmp_path / "r")
    run.write_config({"a": 1})
    ckpt = Checkpointer(run, every_seconds=3600)
    w = box_world()
    assert not ckpt.maybe_save(w, {"x": 1})  # not due yet
    named = []
    for k in range(3):
        w.cycle(10)
        ckpt.save(w, {"x": k, "v": np.float64(0.5)})
        state = json.loads(run.path("checkpoint/state.json").read_text())
        named.append(state["world_file"])
        worlds = sorted(p.name for p in run.path("checkpoint").glob("*.ckpt"))
        # the last two kept, older ones removed; state.previous.json names the one before
        assert worlds == named[-2:] and state["step"] == w.step
        if k:
            previous = json.loads(run.path("checkpoint/state.previous.json").read_text())
            assert previous["world_file"] == named[-2] and previous["step"] == w.step - 10
    back = RunFolder(tmp_path / "r", resume=True)
    world, st = Checkpointer(back).load()
    assert st == {"x": 2, "v": 0.5} and world.state_checksum() == w.state_checksum()
    # a fresh (not resuming) folder never loads a checkpoint
    assert Checkpointer(RunFolder(tmp_path / "new")).load() is None
    # a world file swapped by hand (a complete world, another step) is refused by its checksum,
    # and the previous checkpoint is used
    box_world().save(run.path("checkpoint") / state["world_file"])
    with pytest.warns(UserWarning, match="damaged.*previous checkpoint \\(step 20"):
        world, st = Checkpointer(RunFolder(tmp_path / "r", resume=True)).load()
    assert st["x"] == 1 and world.step == 20
    with pytest.raises(ResultsError, match="every_seconds"):
        Checkpointer(run, every_seconds=0)


def flip_byte(path: Path, at: float = 0.5) -> None:
    data = bytearray(path.read_bytes())
    data[int(at * len(data))] ^= 0x01
    path.write_bytes(bytes(data))


@pytest.fixture(scope="module")
def killed_twice_checkpointed(tmp_path_factory) -> Path:
    killed = tmp_path_factory.mktemp("two") / "killed"
    assert run_in_subprocess(killed, die_after=10) == 9
    return killed


@pytest.fixture
def killed_after_two_checkpoints(killed_twice_checkpointed, tmp_path) -> tuple[Path, dict, dict]:
    """A run killed at block 10, past its checkpoints at blocks 4 and 8 (a copy of one such
    run): (folder, newest state, previous state)."""
    killed = tmp_path / "killed"
    shutil.copytree(killed_twice_checkpointed, killed)
    newest = json.loads((killed / "checkpoint" / "state.json").read_text())
    previous = json.loads((killed / "checkpoint" / "state.previous.json").read_text())
    assert newest["state"]["block"] == 8 and previous["state"]["block"] == 4
    return killed, newest, previous


def test_a_flipped_byte_falls_back_to_the_previous_checkpoint(
    killed_after_two_checkpoints, tmp_path
):
    killed, newest, _ = killed_after_two_checkpoints
    flip_byte(killed / "checkpoint" / newest["world_file"])
    with pytest.warns(UserWarning, match=r"world-000002.ckpt is damaged.*\(step 400"):
        drive(str(killed), resume=True)
    drive(str(tmp_path / "straight"))
    straight = tmp_path / "straight"
    assert (killed / "history.csv").read_bytes() == (straight / "history.csv").read_bytes()
    assert json.loads((killed / "final.json").read_text()) == json.loads(
        (straight / "final.json").read_text()
    )
    for kind in ("particles", "contacts", "cracks", "walls"):
        assert read_pvd(killed / f"{kind}.pvd") == read_pvd(straight / f"{kind}.pvd")
    prov = json.loads((killed / "provenance.json").read_text())
    assert prov["resumed_utc"] >= prov["created_utc"]


def test_a_damaged_state_is_refused_and_the_previous_used(killed_after_two_checkpoints, tmp_path):
    killed, newest, _ = killed_after_two_checkpoints
    state = killed / "checkpoint" / "state.json"
    # A flip that still parses: one digit of the history's byte count.
    text = state.read_text()
    count = str(newest["tracked"]["history:history"]["bytes"])
    state.write_text(text.replace(count, str(int(count) + 1), 1))
    run = RunFolder(killed, resume=True)
    with pytest.warns(UserWarning, match="state.json is damaged"):
        _, st = Checkpointer(run).load()
    assert st["block"] == 4


def test_no_good_checkpoint_left_is_refused(killed_after_two_checkpoints, tmp_path):
    killed, newest, previous = killed_after_two_checkpoints
    folder = killed / "checkpoint"
    flip_byte(folder / newest["world_file"])
    flip_byte(folder / previous["world_file"], at=0.9)
    with pytest.raises(ResultsError, match="no usable checkpoint.*damaged.*damaged.*--overwrite"):
        Checkpointer(RunFolder(killed, resume=True)).load()
    # Both states gone, the worlds left: the message is about the missing state, nothing else.
    (folder / "state.json").unlink()
    (folder / "state.previous.json").unlink()
    with pytest.raises(ResultsError, match="state.json is missing.*state.previous.json is missing"):
        Checkpointer(RunFolder(killed, resume=True)).load()
    # A resumed folder must choose its checkpoint before cutting its histories.
    with pytest.raises(ResultsError, match="after Checkpointer.load"):
        RunFolder(killed, resume=True).history()


def test_resume_refuses_a_changed_config_or_engine(killed_after_two_checkpoints, monkeypatch):
    killed, _, _ = killed_after_two_checkpoints
    before = (killed / "history.csv").read_bytes()
    with pytest.raises(ResultsError, match=r"config differs.*blocks: 12 -> 13") as e:
        RunFolder(killed, resume=True).begin({"test": "box", "blocks": 13})
    assert len(str(e.value).splitlines()) == 1
    with pytest.raises(ResultsError, match=r"scale: \(absent\) -> 2"):
        RunFolder(killed, resume=True).begin({"test": "box", "blocks": BLOCKS, "scale": 2})
    # threads do not change the results: another count resumes
    RunFolder(killed, resume=True).begin({"test": "box", "blocks": BLOCKS, "threads": 4})
    import jointlab

    was = jointlab.__version__
    monkeypatch.setattr(jointlab, "__version__", "99.0")
    changed = rf"another engine.*jointlab_version: \"{re.escape(was)}\" -> \"99.0\""
    with pytest.raises(ResultsError, match=changed):
        RunFolder(killed, resume=True).begin({"test": "box", "blocks": BLOCKS})
    # A refused resume touched nothing.
    assert (killed / "history.csv").read_bytes() == before
    assert "resumed_utc" not in json.loads((killed / "provenance.json").read_text())
