"""What every results module writes with: its error, atomic writes, plain values, display units.

The run folder (:mod:`~jointlab.results.store`), the VTK writer (:mod:`~jointlab.results.vtk`),
the plots, the report, the progress line and the checkpoints all use these; keeping them here
lets those modules depend on this one instead of on each other.
"""

from __future__ import annotations

import math
import os
import secrets
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from jointlab.errors import JointlabError


class ResultsError(JointlabError):
    """A results-layer problem the caller can fix: a folder that is not empty, arrays of
    different lengths, a history row with other columns than the header."""


def atomic_write(path: str | os.PathLike, data: str | bytes) -> Path:
    """Write ``data`` to ``path`` so that a reader (or a run killed halfway) sees either the old
    file or the new one, never a torn one: temp file in the same folder, fsync, rename, then
    fsync the folder so the rename itself survives a power cut."""
    path = Path(path)
    raw = data.encode("utf-8") if isinstance(data, str) else data
    fd, tmp = _create_temp(path)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(raw)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    _fsync_dir(path.parent)
    return path


def _create_temp(path: Path) -> tuple[int, str]:
    """A new, empty temp file beside ``path``, opened for writing, with the permissions of any
    file the process creates (0666 less the umask): tempfile.mkstemp would make it 0600, and the
    rename would pass that on, hiding the run's results from colleagues on a shared server."""
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
    for _ in range(100):
        tmp = str(path.parent / f".{path.name}.{secrets.token_hex(6)}.tmp")
        try:
            return os.open(tmp, flags, 0o666), tmp
        except FileExistsError:  # another writer's temp file of the same name: draw again
            continue
    raise FileExistsError(f"no free temp file name beside {path}")


def _fsync_dir(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:  # some platforms cannot open a directory; the rename is still atomic
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def to_plain(value: Any, *, nan_to_none: bool = True) -> Any:
    """Numpy scalars and arrays, tuples and paths to JSON/TOML-ready Python values. NaN and
    infinities become None (JSON has no NaN) unless ``nan_to_none`` is False."""
    if isinstance(value, Mapping):
        return {str(k): to_plain(v, nan_to_none=nan_to_none) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return to_plain(value.tolist(), nan_to_none=nan_to_none)
    if isinstance(value, list | tuple | set | frozenset):
        return [to_plain(v, nan_to_none=nan_to_none) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and nan_to_none and not math.isfinite(value):
        return None
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    return value


def drop_none(value: Any) -> Any:
    # TOML has no null: a field left at None is simply absent from config.toml.
    if isinstance(value, dict):
        return {k: drop_none(v) for k, v in value.items() if v is not None}
    if isinstance(value, list):
        return [drop_none(v) for v in value if v is not None]
    return value


def display_factor(unit: str) -> float:
    """SI value divided by this factor gives the value in ``unit`` ("MPa" -> 1e6, "mm" ->
    1e-3, "%" -> 0.01, "" -> 1). Units are looked up in :data:`jointlab.units.UNITS`."""
    from jointlab.units import UNITS

    if unit in ("", "-", "1"):
        return 1.0
    if unit in ("deg", "°"):  # angles are reported in degrees already (keys end in _deg)
        return 1.0
    for table in UNITS.values():
        if unit in table:
            return table[unit]
    raise ResultsError(f"unknown display unit {unit!r}; use one of Pa, kPa, MPa, GPa, m, mm, %")


def check_lengths(what: str, arrays: Mapping[str, Any]) -> int:
    """All arrays have the same first dimension; returns it, or raises one clear error."""
    lengths = {k: len(np.asarray(v)) if np.ndim(v) else -1 for k, v in arrays.items()}
    if any(n < 0 for n in lengths.values()):
        scalars = [k for k, n in lengths.items() if n < 0]
        raise ResultsError(f"{what}: {', '.join(scalars)} must be arrays, not single values")
    if len(set(lengths.values())) > 1:
        detail = ", ".join(f"{k} has {n}" for k, n in lengths.items())
        raise ResultsError(f"{what}: arrays must have the same length ({detail})")
    return next(iter(lengths.values()), 0)
