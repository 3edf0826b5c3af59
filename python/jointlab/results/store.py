"""The run folder: one directory per run that says everything about it.

``RunFolder`` creates the folder and writes its plain files: the resolved config (config.toml),
provenance.json, histories (CSV as rows arrive, Parquet on close), tables such as cracks.csv and
summary.json. Everything is SI; column names carry their unit (``shear_stress_pa``).

Resuming: a folder opened with ``resume=True`` checks that its config and the engine are those
the run started with (:meth:`RunFolder.begin`); :class:`jointlab.results.checkpoint.Checkpointer`
then chooses the checkpoint to continue from, and every history or snapshot series opened on it
is cut back to what it held at that checkpoint, so the resumed run appends exactly the rows an
uninterrupted run would have written after it.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import platform
import shutil
import subprocess
import sys
import time
import tomllib
from collections.abc import Mapping
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np

from jointlab.results.files import ResultsError, atomic_write, check_lengths, to_plain
from jointlab.results.fingerprint import check_unchanged, config_record, fingerprint

#: Bumped when the layout of a run folder changes in a way readers must know about.
RUN_FOLDER_FORMAT = 1
#: Files whose presence marks a folder as a jointlab run folder (safe to overwrite or resume).
_MARKERS = ("config.toml", "provenance.json")
CHECKPOINT_DIR = "checkpoint"


def _git_revision(folder: Path) -> tuple[str | None, bool | None]:
    """(commit, dirty) of the source tree holding ``folder``; (None, None) when it is not a git
    checkout or git is missing. Never raises: provenance must not stop a run."""
    try:
        rev = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=folder,
            capture_output=True,
            text=True,
            timeout=5,
        )
        if rev.returncode != 0:
            return None, None
        status = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=folder,
            capture_output=True,
            text=True,
            timeout=5,
        )
        dirty = bool(status.stdout.strip()) if status.returncode == 0 else None
        return rev.stdout.strip() or None, dirty
    except (OSError, subprocess.SubprocessError):
        return None, None


# ---------------------------------------------------------------------------------------------
# Histories


def _cell(value: Any) -> str:
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, bool):
        return "True" if value else "False"
    if isinstance(value, float):
        # Empty cells read as blanks in a spreadsheet and as NaN in pandas; repr round-trips.
        return "" if math.isnan(value) else repr(value)
    if isinstance(value, int | str):
        return str(value)
    raise ResultsError(f"history values must be numbers or strings, got {type(value).__name__}")


class History:
    """Rows of named SI columns, appended as the run goes. Rows reach ``name.csv`` at least
    every ``flush_seconds`` (and at every checkpoint), so a killed run keeps them; ``close()``
    also writes ``name.parquet``. Open it with :meth:`RunFolder.history`."""

    def __init__(
        self, csv_path: Path, *, keep: Mapping[str, Any] | None, flush_seconds: float = 1.0
    ):
        self.csv_path = csv_path
        self.parquet_path = csv_path.with_suffix(".parquet")
        self.name = csv_path.stem
        self.flush_seconds = flush_seconds
        self.columns: list[str] | None = None
        self.rows = 0
        self._closed = False
        if keep is not None and csv_path.exists():
            # Resume: cut the file back to the bytes it held at the checkpoint; rows written
            # after it (perhaps half a line, if the kill came mid-write) are produced again.
            with open(csv_path, "r+b") as f:
                f.truncate(int(keep["bytes"]))
            self.rows = int(keep["rows"])
            self.columns = list(keep["columns"]) if keep.get("columns") else None
            self._file = open(csv_path, "a", newline="", encoding="utf-8")
        else:
            self._file = open(csv_path, "w", newline="", encoding="utf-8")
        self._writer = csv.writer(self._file, lineterminator="\n")
        self._last_flush = time.monotonic()

    def append(self, row: Mapping[str, Any]) -> None:
        """Add one row. The first row fixes the columns; later rows must have the same keys."""
        if self._closed:
            raise ResultsError(f"history {self.name!r} is closed")
        if self.columns is None:
            if not row:
                raise ResultsError(f"history {self.name!r}: the first row has no columns")
            self.columns = [str(k) for k in row]
            self._writer.writerow(self.columns)
        elif len(row) != len(self.columns) or any(k not in row for k in self.columns):
            missing = [k for k in self.columns if k not in row]
            extra = [k for k in row if k not in self.columns]
            raise ResultsError(
                f"history {self.name!r}: row {self.rows + 1} has other columns than the header"
                f" (missing {missing}, unexpected {extra})"
            )
        self._writer.writerow([_cell(row[k]) for k in self.columns])
        self.rows += 1
        now = time.monotonic()
        if now - self._last_flush >= self.flush_seconds:
            self._file.flush()
            self._last_flush = now

    def flush(self, *, fsync: bool = False) -> None:
        if self._closed:
            return
        self._file.flush()
        if fsync:
            os.fsync(self._file.fileno())
        self._last_flush = time.monotonic()

    def _checkpoint(self) -> dict[str, Any]:
        # What a resumed run needs to cut the CSV back to this moment.
        self.flush(fsync=True)
        size = os.fstat(self._file.fileno()).st_size  # only ever appended to: size is position
        return {"rows": self.rows, "bytes": size, "columns": self.columns}

    def close(self) -> None:
        """Flush the CSV and write the Parquet copy (read back from the CSV, so both always hold
        the same rows, including those written before a resume)."""
        if self._closed:
            return
        self._file.close()
        self._closed = True
        import pandas as pd

        if self.columns is None:
            frame = pd.DataFrame()
        else:
            frame = pd.read_csv(self.csv_path)
        frame.to_parquet(self.parquet_path, index=False)

    def __enter__(self) -> History:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


# ---------------------------------------------------------------------------------------------
# The folder


class RunFolder:
    """A run folder at ``path``. A new folder is created; an existing one must be empty, unless
    ``overwrite`` (its contents are deleted, only if it is a jointlab run folder) or ``resume``
    (its contents are kept and histories continue from the last checkpoint)."""

    def __init__(self, path: str | os.PathLike, *, overwrite: bool = False, resume: bool = False):
        if overwrite and resume:
            raise ResultsError("overwrite and resume exclude each other: choose one")
        self.root = Path(path).expanduser().absolute()
        self.resuming = resume
        self._tracked: dict[str, Any] = {}
        # The checkpoint a resume continues from: set by Checkpointer.load (None: there was none).
        self.checkpoint_state: dict[str, Any] | None = None
        self.checkpoint_loaded = False
        self._config_record: dict[str, Any] | None = None
        if self.root.exists() and not self.root.is_dir():
            raise ResultsError(f"run folder {self.root} is a file, not a folder")
        contents = sorted(self.root.iterdir()) if self.root.exists() else []
        is_run = any((self.root / m).exists() for m in _MARKERS)
        if resume:
            if not is_run:
                raise ResultsError(
                    f"nothing to resume in {self.root}: it holds no config.toml or"
                    " provenance.json (start the run with --out instead)"
                )
        elif contents:
            if not overwrite:
                raise ResultsError(
                    f"run folder {self.root} is not empty: choose a new folder, or pass"
                    " overwrite (--overwrite) to replace it, or resume (jointlab resume)"
                )
            if not is_run:
                raise ResultsError(
                    f"refusing to overwrite {self.root}: it is not empty and does not look like"
                    " a jointlab run folder (no config.toml or provenance.json)"
                )
            for p in contents:
                if p.is_dir() and not p.is_symlink():
                    shutil.rmtree(p)
                else:
                    p.unlink()
        self.root.mkdir(parents=True, exist_ok=True)

    def __repr__(self) -> str:
        return f"RunFolder({str(self.root)!r}{', resume' if self.resuming else ''})"

    def path(self, name: str) -> Path:
        """Path of a file in the folder (``run.path("shear.png")``)."""
        return self.root / name

    # -- config and provenance -----------------------------------------------------------------

    def begin(
        self, config: Any, *, seed: int | None = None, threads: int | None = None, **extra: Any
    ) -> None:
        """Start the run: a new run writes config.toml and provenance.json; a resumed one
        checks that ``config`` (read back from its config.toml) and the engine are those it
        started with (:func:`~jointlab.results.fingerprint.check_unchanged`, raising
        ResumeRefused naming what changed), before anything in the folder is touched."""
        if not self.resuming:
            self.write_config(config)
            self.write_provenance(seed=seed, threads=threads, **extra)
            return
        record = config_record(config)
        has_provenance = self.path("provenance.json").exists()
        check_unchanged(
            self.root, self.read_json("provenance.json") if has_provenance else {}, record
        )
        self._config_record = record

    def mark_resumed(self) -> None:
        """Book ``resumed_utc`` (now) in provenance.json: called once a resume has a checkpoint
        to continue from, so the folder never claims a resume that did not happen."""
        if self.path("provenance.json").exists():
            info = self.read_json("provenance.json")
            info["resumed_utc"] = datetime.now(UTC).isoformat(timespec="seconds")
            self.write_json("provenance.json", info)

    def write_config(self, config: Any, name: str = "config.toml") -> Path:
        """The resolved config, SI values, as TOML. Takes a pydantic model or a dict; None
        values are left out (TOML has no null). provenance.json, written after it, records
        it and its hash for a resume to check."""
        import tomli_w

        data = config_record(config)
        if name == "config.toml":
            self._config_record = data
        return atomic_write(self.path(name), tomli_w.dumps(data))

    def read_config(self, name: str = "config.toml") -> dict[str, Any]:
        with open(self.path(name), "rb") as f:
            return tomllib.load(f)

    def write_provenance(
        self, *, seed: int | None = None, threads: int | None = None, **extra: Any
    ) -> Path:
        """provenance.json: what produced this run (versions, git revision, platform, seed,
        threads, command line, UTC time) plus any ``extra`` keys."""
        import jointlab

        package_dir = Path(jointlab.__file__).resolve().parent
        revision, dirty = _git_revision(package_dir)
        info: dict[str, Any] = {
            "run_folder_format": RUN_FOLDER_FORMAT,
            "jointlab_version": jointlab.__version__,
            "git_revision": revision,
            "git_dirty": dirty,
            "python_version": platform.python_version(),
            "numpy_version": np.__version__,
            "platform": platform.platform(),
            "machine": platform.machine(),
            "cpu_count": os.cpu_count(),
            "seed": seed,
            "threads": threads,
            "command_line": list(sys.argv),
            "created_utc": datetime.now(UTC).isoformat(timespec="seconds"),
        }
        try:  # the compiled engine's own versions, when it is built
            from jointlab import engine

            info["checkpoint_format_version"] = engine.CHECKPOINT_FORMAT_VERSION
            info["engine_parallel"] = bool(engine.PARALLEL)
        except ImportError:
            pass
        if self._config_record is not None:
            info |= fingerprint(self._config_record)
        if self.resuming:
            info["resumed_utc"] = info.pop("created_utc")
            old = self.read_json("provenance.json") if self.path("provenance.json").exists() else {}
            info["created_utc"] = old.get("created_utc")
        info.update(to_plain(extra))
        return self.write_json("provenance.json", info)

    # -- results ---------------------------------------------------------------------------------

    def history(self, name: str = "history", *, flush_seconds: float = 1.0) -> History:
        """A :class:`History` writing ``name.csv`` (and ``name.parquet`` on close). When
        resuming, the CSV is cut back to the last checkpoint (or emptied if there was none)."""
        key = f"history:{name}"
        keep = self._resume_point(key)
        h = History(self.path(f"{name}.csv"), keep=keep, flush_seconds=flush_seconds)
        self._tracked[key] = h
        return h

    def snapshots(self, subdir: str = "snapshots", *, law_names=()):
        """A :class:`jointlab.results.vtk.Snapshots` writing VTK snapshots of a world into
        ``subdir`` and .pvd series into the folder; cut back to the checkpoint on resume.
        ``law_names``: the world's contact laws by index, the legend of the ``law`` codes."""
        from jointlab.results.vtk import Snapshots

        key = f"snapshots:{subdir}"
        saved = self._resume_point(key)
        s = Snapshots(self.root, subdir=subdir, entries=saved, law_names=law_names)
        self._tracked[key] = s
        return s

    def _resume_point(self, key: str) -> Any:
        """How far series ``key`` had got at the checkpoint a resume continues from (None on a
        new run, or when no checkpoint was written)."""
        if not self.resuming:
            return None
        if not self.checkpoint_loaded:
            # Opening a series cuts it back to the checkpoint: which one must be known first.
            raise ResultsError(
                "a resumed run folder opens its histories after Checkpointer.load(), which"
                " chooses the checkpoint they are cut back to"
            )
        return (self.checkpoint_state or {}).get("tracked", {}).get(key)

    def _checkpoint_tracked(self) -> dict[str, Any]:
        """Flush every history and series opened on this folder and say how far each got."""
        return {k: obj._checkpoint() for k, obj in self._tracked.items()}

    def write_table(self, name: str, columns: Mapping[str, Any]) -> Path:
        """``name.csv`` from a dict of equal-length arrays. A two-column array (such as a
        contact force) becomes ``key_x`` and ``key_y``."""
        flat: dict[str, np.ndarray] = {}
        for key, values in columns.items():
            arr = np.asarray(values)
            if arr.ndim == 2 and arr.shape[1] in (2, 3):
                for i, axis in enumerate("xyz"[: arr.shape[1]]):
                    flat[f"{key}_{axis}"] = arr[:, i]
            elif arr.ndim == 1:
                flat[key] = arr
            else:
                raise ResultsError(f"table {name!r}: column {key!r} has shape {arr.shape}")
        check_lengths(f"table {name!r}", flat)
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(list(flat))
        for row in zip(*(a.tolist() for a in flat.values()), strict=True):
            w.writerow([_cell(v) for v in row])
        return atomic_write(self.path(f"{name}.csv"), buf.getvalue())

    def write_cracks(self, cracks: Mapping[str, Any], name: str = "cracks") -> Path:
        """The engine's crack log (``World.cracks()``) as ``cracks.csv`` with SI-named columns:
        time_s, step, x_m, y_m, mode (0 tension, 1 shear), mode_name, a, b, width_m,
        normal_stress_pa (compression positive), shear_stress_pa."""
        mode = np.asarray(cracks["mode"]).astype(np.int64)
        table = {
            "time_s": cracks["time"],
            "step": cracks["step"],
            "x_m": cracks["x"],
            "y_m": cracks["y"],
            "mode": mode,
            "mode_name": np.where(mode == 0, "tension", "shear"),
            "a": cracks["a"],
            "b": cracks["b"],
            "width_m": cracks["width"],
            "normal_stress_pa": cracks["normal_stress"],
            "shear_stress_pa": cracks["shear_stress"],
        }
        return self.write_table(name, table)

    def write_summary(self, summary: Mapping[str, Any], name: str = "summary.json") -> Path:
        """summary.json: keys sorted, numpy values converted, NaN and infinities as null."""
        return self.write_json(name, dict(summary))

    def write_json(self, name: str, data: Any) -> Path:
        text = json.dumps(to_plain(data), indent=2, sort_keys=True, allow_nan=False)
        return atomic_write(self.path(name), text + "\n")

    def read_json(self, name: str) -> Any:
        with open(self.path(name), encoding="utf-8") as f:
            return json.load(f)
