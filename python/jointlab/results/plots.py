"""PNG plots for run folders (matplotlib, Agg).

Data come in SI; axes show engineering units (MPa, mm), chosen by the ``*unit`` arguments and
converted here. Figures are built on ``matplotlib.figure.Figure`` directly, never through
pyplot, so no global figure state leaks between runs or Dask worker threads and no display is
needed.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.collections import EllipseCollection, LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from jointlab.results.files import ResultsError, check_lengths, display_factor

DPI = 150
SIZE = (7.0, 4.5)  # inches: 1050 x 675 pixels at DPI
COMPRESSION = "#1f3b73"
TENSION = "#d62728"
MODE_COLOURS = {0: "#d62728", 1: "#1f77b4"}  # tension red, shear blue
MODE_NAMES = {0: "tension", 1: "shear"}


def _label(text: str, unit: str) -> str:
    return f"{text} ({unit})" if unit else text


def _xy_pairs(x: Any, series: Mapping[str, Any], what: str) -> list[tuple[str, Any, Any]]:
    """Each series is y (against the shared x) or its own (x, y) pair."""
    out = []
    for label, values in series.items():
        if isinstance(values, tuple) and len(values) == 2:
            sx, sy = np.asarray(values[0], float), np.asarray(values[1], float)
        else:
            if x is None:
                raise ResultsError(f"{what}: series {label!r} needs x (give x or (x, y))")
            sx, sy = np.asarray(x, float), np.asarray(values, float)
        check_lengths(f"{what}: series {label!r}", {"x": sx, "y": sy})
        out.append((label, sx, sy))
    return out


def _save(fig: Figure, path: str | os.PathLike) -> Path:
    path = Path(path)
    fig.savefig(path, dpi=DPI, bbox_inches="tight")
    return path


def curves(
    path: str | os.PathLike,
    x: Any,
    series: Mapping[str, Any],
    *,
    xlabel: str,
    ylabel: str,
    xunit: str = "mm",
    yunit: str = "MPa",
    marks: Mapping[str, float] | None = None,
    points: Mapping[str, tuple[float, float]] | None = None,
    title: str | None = None,
) -> Path:
    """Curves y(x) on one axis: ``series`` maps a legend label to y (SI, same length as x) or
    to its own (x, y). ``marks`` are horizontal lines (label -> y in SI: a Barton or Patton
    peak), ``points`` labelled markers (label -> (x, y) in SI: the measured peak)."""
    fx, fy = display_factor(xunit), display_factor(yunit)
    fig = Figure(figsize=SIZE)
    ax = fig.add_subplot()
    for label, sx, sy in _xy_pairs(x, series, "curves"):
        ax.plot(sx / fx, sy / fy, label=label, lw=1.4)
    _marks(ax, marks, points, fx, fy)
    ax.set_xlabel(_label(xlabel, xunit))
    ax.set_ylabel(_label(ylabel, yunit))
    if title:
        ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    return _save(fig, path)


def _marks(ax, marks, points, fx: float, fy: float) -> None:
    styles = ["--", ":", "-."]
    for i, (label, y) in enumerate((marks or {}).items()):
        if y is not None and np.isfinite(y):
            ax.axhline(y / fy, ls=styles[i % 3], color="0.3", lw=1.1, label=label)
    for label, (px, py) in (points or {}).items():
        ax.plot([px / fx], [py / fy], "o", ms=6, mfc="none", mew=1.5, label=label)


def two_axes(
    path: str | os.PathLike,
    x: Any,
    left: Mapping[str, Any],
    right: Mapping[str, Any],
    *,
    xlabel: str,
    left_label: str,
    right_label: str,
    xunit: str = "mm",
    left_unit: str = "MPa",
    right_unit: str = "mm",
    marks: Mapping[str, float] | None = None,
    points: Mapping[str, tuple[float, float]] | None = None,
    title: str | None = None,
) -> Path:
    """Two quantities of different units against one x: ``left`` on the left axis (with
    ``marks`` and ``points``), ``right`` dashed on the right one; e.g. shear stress and normal
    displacement against shear displacement."""
    fx, fl, fr = display_factor(xunit), display_factor(left_unit), display_factor(right_unit)
    fig = Figure(figsize=SIZE)
    ax = fig.add_subplot()
    ax2 = ax.twinx()
    colours = iter(f"C{i}" for i in range(10))
    for label, sx, sy in _xy_pairs(x, left, "two_axes (left)"):
        ax.plot(sx / fx, sy / fl, label=label, lw=1.4, color=next(colours))
    for label, sx, sy in _xy_pairs(x, right, "two_axes (right)"):
        ax2.plot(sx / fx, sy / fr, label=label, lw=1.2, ls="--", color=next(colours))
    _marks(ax, marks, points, fx, fl)
    ax.set_xlabel(_label(xlabel, xunit))
    ax.set_ylabel(_label(left_label, left_unit))
    ax2.set_ylabel(_label(right_label, right_unit))
    if title:
        ax.set_title(title)
    ax.grid(alpha=0.3)
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, loc="best", fontsize="small")
    return _save(fig, path)


def _specimen_axes(
    positions: Any, radii: Any, walls: Any, what: str, length_unit: str, bounds: Any = None
):
    pos = np.asarray(positions, float)
    r = np.asarray(radii, float)
    if pos.ndim != 2 or pos.shape[1] != 2:
        raise ResultsError(f"{what}: positions must have shape (N, 2), got {pos.shape}")
    check_lengths(what, {"positions": pos, "radii": r})
    f = display_factor(length_unit)
    fig = Figure(figsize=(7.0, 7.0))
    ax = fig.add_subplot()
    ax.add_collection(
        EllipseCollection(
            2 * r / f,
            2 * r / f,
            np.zeros(len(r)),
            units="xy",
            offsets=pos / f,
            offset_transform=ax.transData,
            facecolors="0.85",
            edgecolors="0.7",
            linewidths=0.2,
        )
    )
    lo, hi = (pos - r[:, None]).min(axis=0), (pos + r[:, None]).max(axis=0)
    if bounds is not None:
        # The container (a test's box): a disc that left it must not stretch the picture.
        (bx0, by0), (bx1, by1) = bounds
        lo = np.maximum(lo, (bx0, by0))
        hi = np.minimum(hi, (bx1, by1))
    if walls is not None and len(walls):
        seg = np.asarray(walls, float).reshape(-1, 2, 2)
        ax.add_collection(LineCollection(seg / f, colors="k", linewidths=1.5))
        # Walls may be far longer than the specimen (PFC-style); show only what is near it.
    pad = 0.05 * max(*(hi - lo), 1e-12)
    ax.set_xlim((lo[0] - pad) / f, (hi[0] + pad) / f)
    ax.set_ylim((lo[1] - pad) / f, (hi[1] + pad) / f)
    ax.set_aspect("equal")
    ax.set_xlabel(_label("x", length_unit))
    ax.set_ylabel(_label("y", length_unit))
    return fig, ax, pos, f


def force_chains(
    path: str | os.PathLike,
    positions: Any,
    radii: Any,
    a: Any,
    b: Any,
    normal_force: Any,
    *,
    walls: Any = None,
    max_width: float = 3.0,
    length_unit: str = "mm",
    title: str | None = None,
    bounds: Any = None,
) -> Path:
    """Contact force chains: a line between the centres of each contact pair (a, b), width in
    proportion to |normal_force| (N/m, compression positive), compression and tension in two
    colours, discs faint, walls ((W, 2, 2) segments) black. ``bounds`` ((x0, y0), (x1, y1), m)
    limits the view to a container, such as the shear box."""
    fig, ax, pos, f = _specimen_axes(positions, radii, walls, "force_chains", length_unit, bounds)
    a, b = np.asarray(a, np.int64), np.asarray(b, np.int64)
    fn = np.asarray(normal_force, float)
    check_lengths("force_chains", {"a": a, "b": b, "normal_force": fn})
    n = len(pos)
    if len(a) and (min(a.min(), b.min()) < 0 or max(a.max(), b.max()) >= n):
        raise ResultsError(f"force_chains: contact indices a, b must lie in 0..{n - 1}")
    fmax = float(np.abs(fn).max()) if len(fn) else 0.0
    if fmax > 0:
        seg = np.stack([pos[a], pos[b]], axis=1) / f
        width = max_width * np.abs(fn) / fmax
        comp = fn >= 0
        for mask, colour in ((comp, COMPRESSION), (~comp, TENSION)):
            if mask.any():
                ax.add_collection(
                    LineCollection(seg[mask], linewidths=width[mask], colors=colour, alpha=0.9)
                )
    handles = [
        Line2D([], [], color=COMPRESSION, lw=2, label=f"compression ({int((fn >= 0).sum())})"),
        Line2D([], [], color=TENSION, lw=2, label=f"tension ({int((fn < 0).sum())})"),
    ]
    ax.legend(handles=handles, loc="upper right", fontsize="small", framealpha=0.8)
    ax.set_title(title or f"Contact normal forces (max |Fn| = {fmax / 1e3:.3g} kN/m)")
    return _save(fig, path)


def world_force_chains(
    path: str | os.PathLike, world: Any, *, title: str | None = None, bounds: Any = None
) -> Path:
    """:func:`force_chains` of an engine world as it is now, with its walls."""
    c = world.contacts()
    return force_chains(
        path,
        world.positions,
        world.radii,
        c["a"],
        c["b"],
        c["normal_force"],
        walls=world.wall_segments,
        title=title,
        bounds=bounds,
    )


def _field(cracks: Mapping[str, Any], *names: str):
    for n in names:
        if n in cracks:
            return np.asarray(cracks[n])
    return None


def crack_map(
    path: str | os.PathLike,
    positions: Any,
    radii: Any,
    cracks: Mapping[str, Any],
    *,
    walls: Any = None,
    length_unit: str = "mm",
    title: str | None = None,
    bounds: Any = None,
) -> Path:
    """Cracks over the specimen, coloured by mode (tension red, shear blue). ``bounds`` as
    for :func:`force_chains`. ``cracks`` is
    ``World.cracks()`` or a cracks.csv table (x/x_m, y/y_m, mode, and optionally a, b and
    width/width_m). With a, b and width each crack is drawn as in PFC: a segment of the bond's
    width at the contact point, perpendicular to the line between the two discs."""
    fig, ax, pos, f = _specimen_axes(positions, radii, walls, "crack_map", length_unit, bounds)
    x, y = _field(cracks, "x", "x_m"), _field(cracks, "y", "y_m")
    mode = _field(cracks, "mode")
    if x is None or y is None or mode is None:
        raise ResultsError("crack_map: cracks needs x, y and mode (World.cracks() or cracks.csv)")
    mode = mode.astype(np.int64)
    a, b, w = _field(cracks, "a"), _field(cracks, "b"), _field(cracks, "width", "width_m")
    cols = {"x": x, "y": y, "mode": mode}
    segments = a is not None and b is not None and w is not None
    if segments:
        cols.update(a=a, b=b, width=w)
    check_lengths("crack_map", cols)
    xy = np.column_stack([x, y]).astype(float)
    if segments and len(xy):
        a, b = a.astype(np.int64), b.astype(np.int64)
        if min(a.min(), b.min()) < 0 or max(a.max(), b.max()) >= len(pos):
            raise ResultsError(f"crack_map: crack indices a, b must lie in 0..{len(pos) - 1}")
        d = pos[b] - pos[a]
        length = np.hypot(d[:, 0], d[:, 1])
        t = np.column_stack([-d[:, 1], d[:, 0]]) / np.where(length > 0, length, 1.0)[:, None]
        half = 0.5 * np.asarray(w, float)[:, None] * t
        seg = np.stack([xy - half, xy + half], axis=1) / f
    handles = []
    for m, colour in MODE_COLOURS.items():
        sel = mode == m
        handles.append(Line2D([], [], color=colour, lw=2, label=f"{MODE_NAMES[m]} ({sel.sum()})"))
        if not sel.any():
            continue
        if segments:
            ax.add_collection(LineCollection(seg[sel], colors=colour, linewidths=1.6))
        else:
            ax.plot(xy[sel, 0] / f, xy[sel, 1] / f, ".", color=colour, ms=4)
    ax.legend(handles=handles, loc="upper right", fontsize="small", framealpha=0.8)
    ax.set_title(title or f"Cracks ({len(mode)})")
    return _save(fig, path)


def profile(
    path: str | os.PathLike,
    x: Any,
    y: Any,
    *,
    unit: str = "mm",
    label: str = "profile",
    title: str | None = None,
    others: Sequence[tuple[str, Any, Any]] = (),
) -> Path:
    """A joint profile y(x) (m), drawn with its vertical exaggeration stated in the title
    (profiles are long and low: at true scale they would be a flat line). ``others`` are
    further (label, x, y) traces, e.g. the opposite wall or the particle surface."""
    f = display_factor(unit)
    traces = [(label, x, y), *others]
    fig = Figure(figsize=(SIZE[0], 3.0))
    ax = fig.add_subplot()
    for lab, tx, ty in traces:
        tx, ty = np.asarray(tx, float), np.asarray(ty, float)
        check_lengths(f"profile {lab!r}", {"x": tx, "y": ty})
        ax.plot(tx / f, ty / f, lw=1.2, label=lab)
    ax.set_xlabel(_label("x", unit))
    ax.set_ylabel(_label("y", unit))
    # Metres per inch along each axis of the drawn box: their ratio is how much taller the
    # relief looks than it is.
    box = ax.get_position()
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    w_in, h_in = box.width * fig.get_figwidth(), box.height * fig.get_figheight()
    ratio = ((x1 - x0) / w_in) / ((y1 - y0) / h_in) if y1 > y0 and h_in > 0 else 1.0
    exaggeration = f" (vertical exaggeration {ratio:.0f}x)" if ratio > 1.5 else ""
    ax.set_title((title or "Joint profile") + exaggeration)
    ax.grid(alpha=0.3)
    if len(traces) > 1:
        ax.legend(fontsize="small")
    return _save(fig, path)
