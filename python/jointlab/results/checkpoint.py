"""Checkpoints of a long run, so that a killed run resumes to the same result.

A checkpoint is two files in ``RUN/checkpoint/``: the engine world (``world-000007.ckpt``,
written atomically by ``World.save``) and ``state.json`` (written atomically here), which names
that world file and its checksum, its step and time, the caller's own state (stage, next
snapshot, peak so far), how far each history and snapshot series opened on the run folder had
got, and a checksum of itself.

Why a new world file each time instead of overwriting ``world.ckpt``: the world is written
first and state.json second. Were both fixed names, a kill between the two writes would leave a
new world beside an old state, and the resumed run would continue from the wrong step. With a
fresh name, state.json always names a complete world that matches it.

The last two checkpoints are kept: before a new state.json replaces the old one, the old one is
copied to ``state.previous.json``, and a world file is deleted only once neither state names
it. Loading checks both checksums (BLAKE2b of the world file's bytes, and of state.json's own
content); a damaged or missing newest checkpoint is reported and the previous one is used, so a
flipped bit costs the time between two checkpoints, never a wrong history.

Use::

    run = RunFolder(out, resume=resume)
    run.begin(cfg, seed=..., threads=...)  # a resume checks the config did not change
    ckpt = Checkpointer(run, every_seconds=300)
    loaded = ckpt.load()                 # None on a fresh run
    world, state = loaded if loaded else (build_world(), {"stage": "shear"})
    hist = run.history()                 # cut back to the checkpoint when resuming
    while ...:
        world.cycle(n)
        hist.append(row)
        ckpt.maybe_save(world, state)    # cheap unless every_seconds have passed
"""

from __future__ import annotations

import hashlib
import json
import re
import shutil
import time
import warnings
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from jointlab.results.files import ResultsError, atomic_write, to_plain
from jointlab.results.store import CHECKPOINT_DIR, RunFolder

#: Version of state.json's layout (2: checksums, and the previous checkpoint kept).
STATE_FORMAT_VERSION = 2
STATE_FILE = "state.json"
PREVIOUS_STATE_FILE = "state.previous.json"
_WORLD_FILE = re.compile(r"^world-(\d+)\.ckpt$")


class DamagedCheckpoint(ResultsError):
    """A checkpoint file whose content is not what was written (or that is missing)."""


def checksum(data: bytes) -> str:
    """The checksum recorded for checkpoint content: ``blake2b:`` and the hex digest."""
    return "blake2b:" + hashlib.blake2b(data).hexdigest()


def file_checksum(path: Path) -> str:
    with open(path, "rb") as f:
        return "blake2b:" + hashlib.file_digest(f, "blake2b").hexdigest()


def _state_checksum(doc: dict[str, Any]) -> str:
    body = {k: v for k, v in doc.items() if k != "checksum"}
    return checksum(json.dumps(body, sort_keys=True).encode("utf-8"))


def read_state(path: Path) -> dict[str, Any]:
    """A state file, its own checksum checked; raises DamagedCheckpoint when it does not match
    (or does not parse), ResultsError when it is of another format version."""
    try:
        doc = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise DamagedCheckpoint(f"{path} cannot be read ({e})") from e
    if not isinstance(doc, dict):
        raise DamagedCheckpoint(f"{path} is not a checkpoint state")
    if doc.get("format_version") != STATE_FORMAT_VERSION:
        raise ResultsError(
            f"checkpoint state {path} has format {doc.get('format_version')}, not"
            f" {STATE_FORMAT_VERSION}: this run was written by another jointlab version"
        )
    if doc.get("checksum") != _state_checksum(doc):
        raise DamagedCheckpoint(f"{path} is damaged (its checksum does not match its content)")
    return doc


def checkpoint_files(root: Path) -> list[Path]:
    """The files of the checkpoint in run folder ``root`` (empty when there is none)."""
    folder = Path(root) / CHECKPOINT_DIR
    return sorted(folder.iterdir()) if folder.is_dir() else []


class Checkpointer:
    """Saves ``world`` and a JSON-able ``state`` dict every ``every_seconds`` of wall time."""

    def __init__(self, run: RunFolder, every_seconds: float = 300.0):
        if not every_seconds > 0:
            raise ResultsError(f"every_seconds = {every_seconds} must be > 0")
        self.run = run
        self.every_seconds = float(every_seconds)
        self.folder = run.root / CHECKPOINT_DIR
        self._last = time.monotonic()
        # Number new worlds after every one on disk, so that no name is ever reused.
        seqs = [int(m[1]) for p in checkpoint_files(run.root) if (m := _WORLD_FILE.match(p.name))]
        self._seq = max(seqs, default=0)
        self.saves = 0

    def due(self) -> bool:
        return time.monotonic() - self._last >= self.every_seconds

    def maybe_save(self, world: Any, state: dict[str, Any] | None = None, *, force=False) -> bool:
        """Save if ``every_seconds`` have passed since the last save (or ``force``). Returns
        whether it saved. Call it at a point where the caller's ``state`` matches ``world``
        (after a cycle, once the history row for that cycle is appended)."""
        if not (force or self.due()):
            return False
        self.save(world, state)
        return True

    def save(self, world: Any, state: dict[str, Any] | None = None) -> Path:
        """Save now; returns the path of state.json."""
        self.folder.mkdir(exist_ok=True)
        self._seq += 1
        world_name = f"world-{self._seq:06d}.ckpt"
        # 1. the world, atomically, under a name no earlier state refers to
        world.save(self.folder / world_name)
        # 2. the state that refers to it (histories are flushed and fsynced first, so every
        #    row it counts is on disk)
        doc = {
            "format_version": STATE_FORMAT_VERSION,
            "seq": self._seq,
            "world_file": world_name,
            "world_checksum": file_checksum(self.folder / world_name),
            "step": int(world.step),
            "time": float(world.time),
            "saved_utc": datetime.now(UTC).isoformat(timespec="seconds"),
            "tracked": self.run._checkpoint_tracked(),
            # NaN survives (Python's json reads it back): a peak not yet seen stays NaN.
            "state": to_plain(state or {}, nan_to_none=False),
        }
        doc["checksum"] = _state_checksum(doc)
        current = self.folder / STATE_FILE
        keep = {world_name}
        if current.exists():
            # 3. the checkpoint so far becomes the previous one (a copy: a kill before step 4
            #    leaves two states naming the same, complete world)
            old = current.read_bytes()
            atomic_write(self.folder / PREVIOUS_STATE_FILE, old)
            try:
                keep.add(json.loads(old)["world_file"])
            except (ValueError, KeyError, TypeError):
                pass  # a damaged state names nothing worth keeping
        # 4. the new state
        path = atomic_write(current, json.dumps(doc, indent=2) + "\n")
        # 5. only now are older worlds unreferenced
        for p in self.folder.glob("world-*.ckpt"):
            if p.name not in keep:
                p.unlink(missing_ok=True)
        self._last = time.monotonic()
        self.saves += 1
        return path

    def load(self) -> tuple[Any, dict[str, Any]] | None:
        """(world, state) from the newest good checkpoint, or None if there is none. A
        checkpoint is read only when the run folder was opened with ``resume=True``; the run
        folder's histories are then cut back to the checkpoint chosen here. Falls back to the
        previous checkpoint (with a warning saying why) when the newest is damaged or missing;
        raises DamagedCheckpoint when no good one is left."""
        if not self.run.resuming:
            return None
        problems: list[str] = []
        for name in (STATE_FILE, PREVIOUS_STATE_FILE):
            path = self.folder / name
            if not path.exists():
                problems.append(f"{path} is missing")
                continue
            try:
                doc = read_state(path)
                world = self._world(doc)
            except DamagedCheckpoint as e:
                problems.append(str(e))
                continue
            if problems:
                warnings.warn(
                    f"{'; '.join(problems)}: resuming from the previous checkpoint"
                    f" (step {doc['step']}, saved {doc['saved_utc']})",
                    stacklevel=2,
                )
            self._chosen(doc)
            self.run.mark_resumed()
            return world, dict(doc["state"])
        files = checkpoint_files(self.run.root)
        if not files:
            self._chosen(None)
            return None  # killed before its first checkpoint: the run starts over
        raise DamagedCheckpoint(
            f"no usable checkpoint in {self.folder}: {'; '.join(problems)}; start the run again"
            " with --overwrite"
        )

    def _chosen(self, doc: dict[str, Any] | None) -> None:
        self.run.checkpoint_state = doc
        self.run.checkpoint_loaded = True
        self._last = time.monotonic()

    def _world(self, doc: dict[str, Any]) -> Any:
        from jointlab.engine import World

        path = self.folder / doc["world_file"]
        if not path.exists():
            raise DamagedCheckpoint(f"checkpoint {path} named by its state is missing")
        if file_checksum(path) != doc["world_checksum"]:
            raise DamagedCheckpoint(
                f"checkpoint {path} is damaged (its checksum does not match the one recorded"
                " when it was written)"
            )
        world = World.load(path)
        if int(world.step) != int(doc["step"]):
            raise DamagedCheckpoint(
                f"checkpoint {path} is at step {world.step} but its state says"
                f" {doc['step']}: the checkpoint folder was changed by hand"
            )
        return world

    def clear(self) -> None:
        """Delete the checkpoint (call it when the run has finished: worlds can be large). The
        folder is renamed away first, so a kill halfway leaves either the whole checkpoint (and
        the run resumes to its end again) or none, never a part that refuses to load."""
        gone = self.folder.with_name(f".{CHECKPOINT_DIR}.deleted")
        if gone.exists():
            shutil.rmtree(gone)
        if not self.folder.exists():
            return
        self.folder.rename(gone)
        shutil.rmtree(gone)
