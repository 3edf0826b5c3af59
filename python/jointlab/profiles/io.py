"""Profile import and export: CSV/TXT (x, y columns) and DXF (LWPOLYLINE, POLYLINE, LINE chains).

Units: profiles are metres inside jointlab. Files may be in m or mm (cm accepted too); the
``unit`` option says which. When it is not given, a CSV header such as ``x_mm,y_mm`` or
``x (mm)`` decides, and a DXF's ``$INSUNITS`` header does; otherwise metres are assumed. Every
problem raises :class:`ProfileError` naming the file and the line (or DXF entity and vertex).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from jointlab.profiles.profile import Profile, ProfileError

UNIT_FACTORS = {"m": 1.0, "cm": 1e-2, "mm": 1e-3}
TEXT_SUFFIXES = {".csv", ".txt", ".dat", ".xy", ".xyz", ".tsv"}
# $INSUNITS codes (DXF reference) for the units a profile drawing uses.
_INSUNITS = {4: "mm", 5: "cm", 6: "m"}
_INSUNITS_CODE = {v: k for k, v in _INSUNITS.items()}
_HEADER_UNIT = re.compile(r"^[xy]\s*[_\[(]\s*(mm|cm|m)\s*[\])]?$", re.IGNORECASE)


def read_profile(path: str | Path, unit: str | None = None, *, layer: str | None = None) -> Profile:
    """Read a profile from CSV/TXT or DXF, chosen by the file suffix."""
    path = Path(path)
    if path.suffix.lower() == ".dxf":
        return read_dxf(path, unit=unit, layer=layer)
    if layer is not None:
        raise ProfileError("layer= applies to DXF files only")
    return read_text(path, unit=unit)


def write_profile(profile: Profile, path: str | Path, unit: str = "m") -> Path:
    """Write CSV (any text suffix) or DXF, chosen by the file suffix."""
    path = Path(path)
    if path.suffix.lower() == ".dxf":
        return write_dxf(profile, path, unit=unit)
    return write_csv(profile, path, unit=unit)


# --- CSV / TXT --------------------------------------------------------------------------------
def read_text(path: str | Path, unit: str | None = None) -> Profile:
    """Read x, y from the first two columns of a text table (comma, semicolon, tab or spaces).

    Blank lines and lines starting with ``#`` are skipped. The first remaining line may be a
    header; if it names columns ``x`` and ``y`` those are used, else the first two columns.

    The column separator is the first data line's: ``;`` if it has one, else a tab, else a
    comma, else spaces; every data line must use it. With ``;``, tabs or spaces a comma inside a
    number is a decimal comma (``1,5;0,2`` is x = 1.5, y = 0.2, as spreadsheets in much of
    Europe write it); with commas between the columns there is none, and a line with more
    columns than the first (``1,5,0,2`` beside ``0,0``) is refused as one written with decimal
    commas. docs/profiles.md lists the formats.
    """
    path = Path(path)
    text = _read_text_file(path)
    xcol, ycol = 0, 1
    header_unit = None
    xs: list[float] = []
    ys: list[float] = []
    rows: list[str] = []
    first: tuple[str, int, int] | None = None  # separator, its line, column count
    seen_line = False
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        where = f"{path.name} line {lineno}"
        if not seen_line:
            seen_line = True  # only the first non-comment line may be a header
            fields = _split(line, _separator(line))
            if not _numeric(fields[0]):
                xcol, ycol, header_unit = _header(fields, where)
                continue
        if first is None:
            sep = _separator(line)
            fields = _split(line, sep)
            first = (sep, lineno, len(fields))
        else:
            fields = _split(line, _same_separator(line, first, where))
        if len(fields) <= max(xcol, ycol):
            raise ProfileError(
                f"{where}: expected at least {max(xcol, ycol) + 1} columns "
                f"(x, y), found {len(fields)}: {line!r}"
            )
        if first[0] == "," and len(fields) > first[2]:
            raise ProfileError(
                f"{where}: {len(fields)} comma-separated columns where line {first[1]} has "
                f"{first[2]}: if the numbers have decimal commas, separate the columns with ';'"
            )
        comma = first[0] != ","
        xs.append(_number(fields[xcol], comma, where, line))
        ys.append(_number(fields[ycol], comma, where, line))
        rows.append(where)
    if not xs:
        raise ProfileError(f"{path.name}: no data rows (expected columns x, y)")
    factor = UNIT_FACTORS[_resolve_unit(unit, header_unit, path.name)]
    return Profile(np.asarray(xs) * factor, np.asarray(ys) * factor, rows=rows)


# How a separator is named in messages.
_SEPARATOR_NAMES = {";": "';'", "\t": "tabs", ",": "','", " ": "spaces"}
# A number written with a decimal comma, alone between spaces ("1,5 0,25").
_DECIMAL_COMMA = re.compile(r"^[-+]?\d*,\d+(?:[eE][-+]?\d+)?$")


def _separator(line: str) -> str:
    """The column separator of a line: ';', a tab, ',' or ' ' (runs of spaces), in that order,
    except that a line of space-separated decimal-comma numbers ("1,5 0,2") is spaces."""
    if ";" in line:
        return ";"
    if "\t" in line:
        return "\t"
    if "," in line:
        words = line.split()
        if len(words) > 1 and all(_DECIMAL_COMMA.match(w) or _numeric(w) for w in words):
            return " "
        return ","
    return " "


def _split(line: str, sep: str) -> list[str]:
    parts = line.split() if sep == " " else line.split(sep)
    return [p.strip() for p in parts if p.strip() != ""]


def _same_separator(line: str, first: tuple[str, int, int], where: str) -> str:
    """The file's separator, or a ProfileError naming both when this line uses another."""
    sep, first_line, _ = first
    own = _separator(line)
    # A line of one column has no separator of its own; the column count check reports it.
    if own != sep and (own != " " or len(line.split()) > 1) and (own, sep) != (",", " "):
        raise ProfileError(
            f"{where}: columns separated by {_SEPARATOR_NAMES[own]} where line {first_line} "
            f"separates them by {_SEPARATOR_NAMES[sep]}; use one separator in the whole file"
        )
    return sep


def _number(field: str, decimal_comma: bool, where: str, line: str) -> float:
    text = field
    if decimal_comma and "," in field:
        if "." in field or field.count(",") > 1:
            raise ProfileError(
                f"{where}: cannot read {field!r} as a number: it has a decimal comma and other "
                "separators (write numbers without thousands separators)"
            )
        text = field.replace(",", ".")
    try:
        return float(text)
    except ValueError:
        raise ProfileError(f"{where}: cannot read {line!r} as two numbers x, y") from None


def write_csv(profile: Profile, path: str | Path, unit: str = "m") -> Path:
    """Write ``x_<unit>,y_<unit>`` columns with 17 significant digits (lossless in metres)."""
    path = Path(path)
    factor = UNIT_FACTORS[_check_unit(unit)]
    data = np.column_stack([profile.x / factor, profile.y / factor])
    lines = [f"x_{unit},y_{unit}"] + [f"{x:.17g},{y:.17g}" for x, y in data]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _read_text_file(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise ProfileError(f"profile file {str(path)!r} does not exist") from None
    except (OSError, UnicodeDecodeError) as e:
        raise ProfileError(f"cannot read profile file {str(path)!r}: {e}") from None


def _numeric(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


def _header(fields: list[str], where: str) -> tuple[int, int, str | None]:
    names = [f.strip().strip('"').strip("'") for f in fields]
    lower = [n.lower() for n in names]

    def find(axis: str) -> int | None:
        for i, n in enumerate(lower):
            if n == axis or (_HEADER_UNIT.match(n) and n.startswith(axis)):
                return i
        return None

    xi, yi = find("x"), find("y")
    if (xi is None) != (yi is None):
        raise ProfileError(f"{where}: header {names} names only one of the columns x and y")
    if xi is None:
        xi, yi = 0, 1
    units = {m.group(1).lower() for i in (xi, yi) if (m := _HEADER_UNIT.match(lower[i]))}
    if len(units) > 1:
        raise ProfileError(f"{where}: header gives x and y in different units {sorted(units)}")
    return xi, yi, units.pop() if units else None


def _check_unit(unit: str) -> str:
    if unit not in UNIT_FACTORS:
        raise ProfileError(f"unit must be one of {', '.join(UNIT_FACTORS)}, got {unit!r}")
    return unit


def _resolve_unit(unit: str | None, from_file: str | None, name: str) -> str:
    if unit is None:
        return from_file or "m"
    _check_unit(unit)
    if from_file is not None and from_file != unit:
        raise ProfileError(
            f"{name} says its coordinates are in {from_file} but unit={unit!r} "
            "was given; drop the option or fix the file"
        )
    return unit


# --- DXF --------------------------------------------------------------------------------------
def read_dxf(path: str | Path, unit: str | None = None, *, layer: str | None = None) -> Profile:
    """Read one profile polyline from a DXF model space.

    Candidates are each LWPOLYLINE, each 2D/3D POLYLINE and each chain of LINEs joined end to
    end (z is ignored, bulges are ignored: arcs are read as their chords). Exactly one candidate
    must remain after the optional ``layer`` filter. A chain drawn right to left is reversed.
    """
    import ezdxf

    path = Path(path)
    if not path.exists():
        raise ProfileError(f"DXF file {str(path)!r} does not exist")
    try:
        doc = ezdxf.readfile(path)
    except (ezdxf.DXFError, OSError, ValueError, UnicodeDecodeError) as e:
        first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        raise ProfileError(
            f"{path.name} is not a readable DXF file ({first}); export it again "
            "from CAD (any DXF version, ASCII)"
        ) from None
    chains = _dxf_chains(doc.modelspace(), layer)
    if not chains:
        where = f" on layer {layer!r}" if layer else ""
        raise ProfileError(
            f"{path.name}: no LWPOLYLINE, POLYLINE or LINE found{where}; "
            "draw the profile as one polyline"
        )
    if len(chains) > 1:
        listing = "; ".join(f"{c[0]} ({len(c[1])} vertices)" for c in chains[:5])
        raise ProfileError(
            f"{path.name}: {len(chains)} separate polylines found ({listing}); "
            "keep only the profile or pick its layer with layer=/--layer"
        )
    label, pts = chains[0]
    pts = np.asarray(pts, dtype=np.float64)
    rows = [f"{path.name} {label} vertex {k + 1}" for k in range(len(pts))]
    if len(pts) >= 2 and pts[0, 0] > pts[-1, 0]:
        pts, rows = pts[::-1], rows[::-1]
    insunits = int(doc.header.get("$INSUNITS", 0))
    from_file = _INSUNITS.get(insunits)
    resolved = _check_unit(unit) if unit is not None else (from_file or "m")
    factor = UNIT_FACTORS[resolved]
    return Profile(pts[:, 0] * factor, pts[:, 1] * factor, rows=rows)


def write_dxf(profile: Profile, path: str | Path, unit: str = "m", layer: str = "JOINT") -> Path:
    """Write the profile as one LWPOLYLINE with ``$INSUNITS`` set to ``unit``."""
    import ezdxf

    path = Path(path)
    factor = UNIT_FACTORS[_check_unit(unit)]
    doc = ezdxf.new("R2010", units=_INSUNITS_CODE[unit])
    doc.layers.add(layer)
    pts = [
        (float(x) / factor, float(y) / factor) for x, y in zip(profile.x, profile.y, strict=True)
    ]
    doc.modelspace().add_lwpolyline(pts, format="xy", dxfattribs={"layer": layer})
    doc.saveas(path)
    return path


def _dxf_chains(msp, layer: str | None) -> list[tuple[str, list[tuple[float, float]]]]:
    def keep(e) -> bool:
        return layer is None or e.dxf.layer == layer

    chains: list[tuple[str, list[tuple[float, float]]]] = []
    for e in msp.query("LWPOLYLINE"):
        if keep(e):
            pts = [(float(x), float(y)) for x, y in e.get_points("xy")]
            chains.append((_label(e), _closed(pts, e.closed)))
    for e in msp.query("POLYLINE"):
        if keep(e) and (e.is_2d_polyline or e.is_3d_polyline):
            pts = [(float(v.dxf.location.x), float(v.dxf.location.y)) for v in e.vertices]
            chains.append((_label(e), _closed(pts, e.is_closed)))
    lines = [e for e in msp.query("LINE") if keep(e)]
    chains.extend(_chain_lines(lines))
    return [c for c in chains if c[1]]


def _label(e) -> str:
    return f"{e.dxftype()} (handle {e.dxf.handle}, layer {e.dxf.layer!r})"


def _closed(pts: list[tuple[float, float]], closed: bool) -> list[tuple[float, float]]:
    # A closed outline (say a specimen box) is not a profile; appending the first vertex lets
    # the Profile check report the point where x turns back.
    return pts + pts[:1] if closed and pts else pts


def _chain_lines(lines) -> list[tuple[str, list[tuple[float, float]]]]:
    """Join LINE entities that share end points into chains (exact CAD snaps, 1e-9 relative)."""
    if not lines:
        return []
    segs = [
        ((float(e.dxf.start.x), float(e.dxf.start.y)), (float(e.dxf.end.x), float(e.dxf.end.y)), e)
        for e in lines
    ]
    allpts = np.array([p for s in segs for p in s[:2]])
    tol = 1e-9 * max(float(np.ptp(allpts[:, 0])), float(np.ptp(allpts[:, 1])), 1e-300)

    def key(p):
        return (round(p[0] / tol), round(p[1] / tol))

    ends: dict[tuple[int, int], list[int]] = {}
    for i, (a, b, _) in enumerate(segs):
        for p in (a, b):
            ends.setdefault(key(p), []).append(i)
    for k, users in ends.items():
        if len(users) > 2:
            e = segs[users[0]][2]
            raise ProfileError(
                f"LINE chain branches at ({k[0] * tol:.6g}, {k[1] * tol:.6g}) "
                f"where {len(users)} lines meet (first: {_label(e)}); "
                "a profile must be a single path"
            )
    used = [False] * len(segs)
    chains = []
    for start in range(len(segs)):
        if used[start]:
            continue
        used[start] = True
        a, b, e = segs[start]
        path = [a, b]
        for forward in (True, False):  # grow from the tail, then from the head
            while True:
                tip = path[-1] if forward else path[0]
                nxt = [j for j in ends[key(tip)] if not used[j]]
                if not nxt:
                    break
                j = nxt[0]
                used[j] = True
                p, q, _ = segs[j]
                other = q if key(p) == key(tip) else p
                if forward:
                    path.append(other)
                else:
                    path.insert(0, other)
        chains.append((f"LINE chain from {_label(e)}", path))
    return chains
