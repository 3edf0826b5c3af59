"""Checkpoints of a long run, so that a killed run resumes to the same result.

A checkpoint is two files in ``RUN/checkpoint/``: the engine world (``world-000007.ckpt``,
written atomically by ``World.save``) and ``state.json`` (written atomically here), which names
that world file, its step and time, the caller's own state (stage, next snapshot, peak so far),
and how far each history and snapshot series opened on the run folder had got.

Why a new world file each time instead of overwriting ``world.ckpt``: the world is written
first and state.json second. Were both fixed names, a kill between the two writes would leave a
new world beside an old state, and the resumed run would continue from the wrong step. With a
fresh name, state.json always names a complete world that matches it; the previous world file
is deleted only after the new state.json is in place.

Use::

    run = RunFolder(out, resume=resume)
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

import time
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from jointlab.results.files import ResultsError, atomic_write, to_plain
from jointlab.results.store import CHECKPOINT_DIR, STATE_FILE, RunFolder, read_checkpoint_state

#: Version of state.json's layout.
STATE_FORMAT_VERSION = 1


class Checkpointer:
    """Saves ``world`` and a JSON-able ``state`` dict every ``every_seconds`` of wall time."""

    def __init__(self, run: RunFolder, every_seconds: float = 300.0):
        if not every_seconds > 0:
            raise ResultsError(f"every_seconds = {every_seconds} must be > 0")
        self.run = run
        self.every_seconds = float(every_seconds)
        self.folder = run.root / CHECKPOINT_DIR
        self._last = time.monotonic()
        previous = read_checkpoint_state(run.root)
        self._seq = int(previous["seq"]) if previous else 0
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
        old = read_checkpoint_state(self.run.root)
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
            "step": int(world.step),
            "time": float(world.time),
            "saved_utc": datetime.now(UTC).isoformat(timespec="seconds"),
            "tracked": self.run._checkpoint_tracked(),
            # NaN survives (Python's json reads it back): a peak not yet seen stays NaN.
            "state": to_plain(state or {}, nan_to_none=False),
        }
        import json

        path = atomic_write(self.folder / STATE_FILE, json.dumps(doc, indent=2) + "\n")
        # 3. only now is the previous world unreferenced
        if old and old.get("world_file") != world_name:
            (self.folder / old["world_file"]).unlink(missing_ok=True)
        self._last = time.monotonic()
        self.saves += 1
        return path

    def load(self) -> tuple[Any, dict[str, Any]] | None:
        """(world, state) from the last checkpoint, or None if there is none. A checkpoint is
        read only when the run folder was opened with ``resume=True``."""
        doc = self.run.checkpoint_state if self.run.resuming else None
        if doc is None:
            return None
        if doc.get("format_version") != STATE_FORMAT_VERSION:
            raise ResultsError(
                f"checkpoint state format {doc.get('format_version')} is not"
                f" {STATE_FORMAT_VERSION}: this run was written by another jointlab version"
            )
        from jointlab.engine import World

        path = self.folder / doc["world_file"]
        if not path.exists():
            raise ResultsError(f"checkpoint {path} named by state.json is missing")
        world = World.load(path)
        if int(world.step) != int(doc["step"]):
            raise ResultsError(
                f"checkpoint {path} is at step {world.step} but state.json says"
                f" {doc['step']}: the checkpoint folder was changed by hand"
            )
        self._last = time.monotonic()
        return world, dict(doc["state"])

    def clear(self) -> None:
        """Delete the checkpoint (call it when the run has finished: worlds can be large)."""
        if not self.folder.exists():
            return
        for p in self.folder.iterdir():
            p.unlink()
        self.folder.rmdir()
