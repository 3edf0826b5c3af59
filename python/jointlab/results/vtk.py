"""VTK XML PolyData (.vtp) and collection (.pvd) files, written directly with numpy.

Encoding: inline base64 "binary" DataArrays (little-endian, UInt64 size header), not ASCII.
Why: values round-trip bit for bit (ASCII would need 17 digits per float to do so, about twice
the size), files stay about a third larger than raw bytes, they remain one self-contained XML
document that ParaView and VisIt open, and Python's base64 + numpy read them back in a line (see
:func:`read_vtp`). Uncompressed, because zlib saves little on float noise and a reader then
needs the block layout.

Points are 3D (z = 0). Per-point or per-cell arrays may be scalars (N,) or vectors (N, 2) or
(N, 3); 2-component vectors are padded with z = 0 so ParaView treats them as vectors (glyphs,
Calculator). Particles carry one vertex cell each, so they render without a filter; to see
discs, apply Glyph (Sphere, scale array ``radius``, scale factor 2).
"""

from __future__ import annotations

import base64
import os
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any
from xml.sax.saxutils import quoteattr

import numpy as np

from jointlab.results.files import ResultsError, atomic_write, check_lengths

_VTK_TYPES = {
    np.dtype("<f8"): "Float64",
    np.dtype("<f4"): "Float32",
    np.dtype("<i8"): "Int64",
    np.dtype("<i4"): "Int32",
    np.dtype("<i2"): "Int16",
    np.dtype("<i1"): "Int8",
    np.dtype("<u8"): "UInt64",
    np.dtype("<u4"): "UInt32",
    np.dtype("<u2"): "UInt16",
    np.dtype("u1"): "UInt8",
}
_NUMPY_TYPES = {v: k for k, v in _VTK_TYPES.items()}


def _prepare(name: str, values: Any, n: int) -> np.ndarray:
    arr = np.asarray(values)
    if arr.dtype == bool:
        arr = arr.astype(np.uint8)
    if arr.dtype.kind not in "fiu":
        raise ResultsError(f"VTK array {name!r} must be numeric, not {arr.dtype}")
    arr = arr.astype(arr.dtype.newbyteorder("<"), copy=False)
    if arr.ndim == 2 and arr.shape[1] == 2:
        arr = np.column_stack([arr, np.zeros(len(arr), arr.dtype)])
    if arr.ndim not in (1, 2) or (arr.ndim == 2 and arr.shape[1] != 3):
        raise ResultsError(f"VTK array {name!r} has shape {arr.shape}; expected (N,), (N,2), (N,3)")
    if len(arr) != n:
        raise ResultsError(f"VTK array {name!r} has {len(arr)} entries, expected {n}")
    return np.ascontiguousarray(arr)


def _data_array(arr: np.ndarray, name: str | None = None) -> str:
    comps = 1 if arr.ndim == 1 else arr.shape[1]
    raw = arr.tobytes()
    payload = base64.b64encode(np.uint64(len(raw)).astype("<u8").tobytes() + raw).decode("ascii")
    attrs = f'type="{_VTK_TYPES[arr.dtype]}"'
    if name is not None:
        attrs += f" Name={quoteattr(name)}"
    if comps > 1:
        attrs += f' NumberOfComponents="{comps}"'
    return f'<DataArray {attrs} format="binary">{payload}</DataArray>'


def _field_data(arrays: Mapping[str, Sequence[str]]) -> list[str]:
    """<FieldData> of string arrays (one value per tuple), as VTK writes a vtkStringArray in
    binary: each string's UTF-8 bytes followed by a NUL, the whole block behind its size."""
    if not arrays:
        return []
    out = ["<FieldData>"]
    for name, values in arrays.items():
        raw = b"".join(str(v).encode("utf-8") + b"\0" for v in values)
        payload = base64.b64encode(np.uint64(len(raw)).astype("<u8").tobytes() + raw).decode()
        out.append(
            f'<DataArray type="String" Name={quoteattr(name)} NumberOfTuples="{len(values)}"'
            f' format="binary">{payload}</DataArray>'
        )
    return [*out, "</FieldData>"]


def _points3(what: str, xy: Any) -> np.ndarray:
    p = np.asarray(xy, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] not in (2, 3):
        raise ResultsError(f"{what} must have shape (N, 2), got {p.shape}")
    if p.shape[1] == 2:
        p = np.column_stack([p, np.zeros(len(p))])
    return np.ascontiguousarray(p, dtype="<f8")


def _write_polydata(
    path: str | os.PathLike,
    points: np.ndarray,
    *,
    verts: bool,
    lines: np.ndarray | None,
    point_data: Mapping[str, Any],
    cell_data: Mapping[str, Any],
    field_data: Mapping[str, Sequence[str]] | None = None,
) -> Path:
    n = len(points)
    n_cells = n if verts else (len(lines) if lines is not None else 0)
    pd = [_data_array(_prepare(k, v, n), k) for k, v in point_data.items()]
    cd = [_data_array(_prepare(k, v, n_cells), k) for k, v in cell_data.items()]
    out = [
        '<?xml version="1.0"?>',
        '<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" header_type="UInt64">',
        "<PolyData>",
        *_field_data(field_data or {}),
        f'<Piece NumberOfPoints="{n}" NumberOfVerts="{n if verts else 0}"'
        f' NumberOfLines="{0 if verts else n_cells}" NumberOfStrips="0" NumberOfPolys="0">',
        "<PointData>",
        *pd,
        "</PointData>",
        "<CellData>",
        *cd,
        "</CellData>",
        "<Points>",
        _data_array(points),
        "</Points>",
    ]
    if verts:
        conn = np.arange(n, dtype="<i8")
        offsets = np.arange(1, n + 1, dtype="<i8")
        out += ["<Verts>", _data_array(conn, "connectivity"), _data_array(offsets, "offsets")]
        out += ["</Verts>"]
    if lines is not None:
        conn = np.ascontiguousarray(lines, dtype="<i8").ravel()
        offsets = np.arange(2, 2 * len(lines) + 1, 2, dtype="<i8")
        out += ["<Lines>", _data_array(conn, "connectivity"), _data_array(offsets, "offsets")]
        out += ["</Lines>"]
    out += ["</Piece>", "</PolyData>", "</VTKFile>", ""]
    # Atomic: ParaView may be watching the series while the run writes it.
    return atomic_write(path, "\n".join(out))


def write_particles(
    path: str | os.PathLike,
    positions: Any,
    radii: Any,
    point_data: Mapping[str, Any] | None = None,
) -> Path:
    """Discs as points (one vertex cell each) with a ``radius`` array (m) and any other
    per-particle arrays (velocity m/s, force N/m, group, ...)."""
    pts = _points3("positions", positions)
    r = np.asarray(radii, dtype=np.float64)
    check_lengths(f"write_particles {Path(path).name}", {"positions": pts, "radii": r})
    data = {"radius": r, **(point_data or {})}
    return _write_polydata(path, pts, verts=True, lines=None, point_data=data, cell_data={})


def write_contacts(
    path: str | os.PathLike,
    p_a: Any,
    p_b: Any,
    cell_data: Mapping[str, Any] | None = None,
    field_data: Mapping[str, Sequence[str]] | None = None,
) -> Path:
    """Contacts as line cells from ``p_a[i]`` to ``p_b[i]`` (usually the two disc centres), with
    per-contact arrays such as normal_force (N/m, compression positive): force chains.
    ``field_data``: string arrays of the whole file (the legend of a code array)."""
    a = _points3("p_a", p_a)
    b = _points3("p_b", p_b)
    check_lengths(f"write_contacts {Path(path).name}", {"p_a": a, "p_b": b})
    m = len(a)
    pts = np.empty((2 * m, 3), dtype="<f8")
    pts[0::2], pts[1::2] = a, b
    lines = np.arange(2 * m, dtype=np.int64).reshape(m, 2)
    return _write_polydata(
        path,
        pts,
        verts=False,
        lines=lines,
        point_data={},
        cell_data=dict(cell_data or {}),
        field_data=field_data,
    )


def write_points(
    path: str | os.PathLike, xy: Any, point_data: Mapping[str, Any] | None = None
) -> Path:
    """Points with per-point arrays (cracks: mode, width, time, stresses)."""
    pts = _points3("xy", xy)
    return _write_polydata(
        path, pts, verts=True, lines=None, point_data=dict(point_data or {}), cell_data={}
    )


def write_segments(
    path: str | os.PathLike, segments: Any, cell_data: Mapping[str, Any] | None = None
) -> Path:
    """Line segments of shape (W, 2, 2) (``World.wall_segments``)."""
    s = np.asarray(segments, dtype=np.float64).reshape(-1, 2, 2)
    return write_contacts(path, s[:, 0], s[:, 1], cell_data)


def read_vtp(path: str | os.PathLike) -> dict[str, Any]:
    """Read a .vtp written here (binary or ASCII DataArrays, uncompressed) back to numpy:
    ``{"points": (N, 3), "point_data": {...}, "cell_data": {...}, "verts": {...},
    "lines": {...}, "field_data": {...}}`` where verts and lines hold ``connectivity`` and
    ``offsets`` and field data string arrays are lists of str."""
    root = ET.parse(path).getroot()
    if root.get("type") != "PolyData" or root.get("compressor"):
        raise ResultsError(f"{path}: not an uncompressed VTK PolyData file")
    header = np.dtype(_NUMPY_TYPES[root.get("header_type", "UInt32")])
    piece = root.find("PolyData/Piece")

    def decode(el: ET.Element) -> Any:
        if el.get("type") == "String":
            raw = base64.b64decode((el.text or "").strip())
            size = int(np.frombuffer(raw[: header.itemsize], header)[0])
            text = raw[header.itemsize : header.itemsize + size].decode("utf-8")
            return text.split("\0")[: int(el.get("NumberOfTuples", "0"))]
        dtype = _NUMPY_TYPES[el.get("type")]
        text = (el.text or "").strip()
        if el.get("format") == "ascii":
            arr = np.array(text.split(), dtype=dtype)
        else:
            raw = base64.b64decode(text)
            size = int(np.frombuffer(raw[: header.itemsize], header)[0])
            arr = np.frombuffer(raw[header.itemsize : header.itemsize + size], dtype).copy()
        comps = int(el.get("NumberOfComponents", "1"))
        return arr.reshape(-1, comps) if comps > 1 else arr

    def group(tag: str, parent: ET.Element = piece) -> dict[str, Any]:
        el = parent.find(tag)
        return {} if el is None else {d.get("Name"): decode(d) for d in el.findall("DataArray")}

    return {
        "points": decode(piece.find("Points/DataArray")),
        "point_data": group("PointData"),
        "cell_data": group("CellData"),
        "verts": group("Verts"),
        "lines": group("Lines"),
        "field_data": group("FieldData", root.find("PolyData")),
    }


class Series:
    """A ParaView collection (``folder/name.pvd``) of files, each at a value (time, or shear
    displacement, or strain). The .pvd is rewritten atomically on each :meth:`add`, sorted by
    value, so it is always a valid file that names only files already written."""

    def __init__(self, folder: str | os.PathLike, name: str, entries=None):
        self.folder = Path(folder)
        self.name = name
        self.path = self.folder / f"{name}.pvd"
        self.entries: list[tuple[float, str]] = [(float(v), str(f)) for v, f in entries or []]
        if entries is not None:
            self._write()

    def add(self, value: float, filename: str | os.PathLike) -> None:
        """Add ``filename`` (absolute, or relative to the .pvd's folder) at ``value``."""
        f = Path(filename)
        if f.is_absolute():
            f = f.relative_to(self.folder)
        self.entries.append((float(value), f.as_posix()))
        self._write()

    def _write(self) -> None:
        rows = [
            f'<DataSet timestep="{v!r}" group="" part="0" file={quoteattr(f)}/>'
            for v, f in sorted(self.entries, key=lambda e: e[0])
        ]
        text = "\n".join(
            [
                '<?xml version="1.0"?>',
                '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
                "<Collection>",
                *rows,
                "</Collection>",
                "</VTKFile>",
                "",
            ]
        )
        atomic_write(self.path, text)


def read_pvd(path: str | os.PathLike) -> list[tuple[float, str]]:
    """(value, file) entries of a .pvd collection, in file order."""
    root = ET.parse(path).getroot()
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


class Snapshots:
    """Snapshots of an engine world into ``folder/subdir``: particles, contacts (force chains),
    cracks so far and walls, one .vtp each per snapshot, and four .pvd series in ``folder``
    (particles.pvd, contacts.pvd, cracks.pvd, walls.pvd). Open it with
    :meth:`jointlab.results.store.RunFolder.snapshots` so that it resumes with the run."""

    KINDS = ("particles", "contacts", "cracks", "walls")

    def __init__(
        self,
        folder: str | os.PathLike,
        subdir: str = "snapshots",
        entries=None,
        law_names: Sequence[str] = (),
    ):
        self.folder = Path(folder)
        self.subdir = subdir
        # The names of the contact laws by index: the legend of the contacts' ``law`` codes,
        # written into every contacts file as the field data array ``law_names``.
        self.law_names = tuple(law_names)
        (self.folder / subdir).mkdir(parents=True, exist_ok=True)
        saved = entries or {}
        # On resume each series is cut back to the checkpoint; later files get overwritten.
        self.series = {
            k: Series(self.folder, k, saved.get(k, []) if entries is not None else None)
            for k in self.KINDS
        }

    def write(
        self, world: Any, value: float, label: str | None = None, *, replace: bool = False
    ) -> dict[str, Path]:
        """Write one snapshot of ``world`` at ``value`` (time in s, or shear displacement in m,
        as the test chooses); ``label`` (e.g. "peak") goes into the file names. With
        ``replace``, a labelled snapshot overwrites the previous one of that label (files
        ``particles_peak.vtp``...), so a run can keep "the peak so far" up to date."""
        if replace and not label:
            raise ResultsError("Snapshots.write: replace=True needs a label")
        if replace:
            tag = label
        else:
            tag = f"{self.count:04d}_{label}" if label else f"{self.count:04d}"
        d = self.folder / self.subdir
        pos, r = world.positions, world.radii
        files = {
            "particles": write_particles(
                d / f"particles_{tag}.vtp",
                pos,
                r,
                {
                    "id": np.arange(len(r), dtype=np.int64),
                    "group": world.groups,
                    "velocity": world.velocities,
                    "force": world.forces,
                    "angular_velocity": world.angular_velocities,
                    "rotation": world.rotations,
                    # Bit j set: the disc was on side 2 (above) of joint j when recorded.
                    "joint_sides": world.joint_sides,
                },
            ),
        }
        c = world.contacts()
        a, b = np.asarray(c["a"], dtype=np.int64), np.asarray(c["b"], dtype=np.int64)
        files["contacts"] = write_contacts(
            d / f"contacts_{tag}.vtp",
            pos[a],
            pos[b],
            {
                "normal_force": c["normal_force"],
                "shear_force": c["shear_force"],
                "force": c["force"],
                "law": np.asarray(c["law"]).astype(np.int32),
                "a": a,
                "b": b,
            },
            {"law_names": self.law_names} if self.law_names else None,
        )
        cr = world.cracks()
        files["cracks"] = write_points(
            d / f"cracks_{tag}.vtp",
            np.column_stack([cr["x"], cr["y"]]),
            {
                "mode": np.asarray(cr["mode"]).astype(np.int32),
                "time": cr["time"],
                "step": np.asarray(cr["step"]).astype(np.int64),
                "width": cr["width"],
                "normal_stress": cr["normal_stress"],
                "shear_stress": cr["shear_stress"],
                "a": np.asarray(cr["a"]).astype(np.int64),
                "b": np.asarray(cr["b"]).astype(np.int64),
            },
        )
        files["walls"] = write_segments(
            d / f"walls_{tag}.vtp",
            world.wall_segments,
            {"force": world.wall_forces, "velocity": world.wall_velocities},
        )
        for kind, f in files.items():
            series = self.series[kind]
            if replace:
                name = f.relative_to(self.folder).as_posix()
                series.entries = [e for e in series.entries if e[1] != name]
            series.add(value, f)
        return files

    @property
    def count(self) -> int:
        """Snapshots in the series; numbered file names never repeat because it only grows."""
        return len(self.series["particles"].entries)

    def _checkpoint(self) -> dict[str, list]:
        return {k: [list(e) for e in s.entries] for k, s in self.series.items()}
