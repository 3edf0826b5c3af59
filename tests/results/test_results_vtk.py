"""VTK .vtp and .pvd files: written, read back, arrays checked; snapshots of an engine world."""

import xml.etree.ElementTree as ET

import numpy as np
import pytest
from worlds_for_results import broken_pair, squeezed_world

from jointlab.results import ResultsError, RunFolder, Series, read_vtp
from jointlab.results.vtk import read_pvd, write_contacts, write_particles, write_points


def test_particles_round_trip(tmp_path):
    rng = np.random.default_rng(1)
    pos = rng.uniform(0, 0.1, (50, 2))
    r = rng.uniform(1e-3, 2e-3, 50)
    force = rng.normal(size=(50, 2))
    group = np.arange(50, dtype=np.uint32) % 3
    path = write_particles(
        tmp_path / "p.vtp", pos, r, {"force": force, "group": group, "flag": group == 1}
    )
    ET.parse(path)  # well-formed XML
    d = read_vtp(path)
    assert d["points"].shape == (50, 3)
    np.testing.assert_array_equal(d["points"][:, :2], pos)  # bit for bit
    assert (d["points"][:, 2] == 0).all()
    np.testing.assert_array_equal(d["point_data"]["radius"], r)
    np.testing.assert_array_equal(d["point_data"]["force"][:, :2], force)
    assert d["point_data"]["force"].shape == (50, 3)  # 2D vectors padded for ParaView
    assert d["point_data"]["group"].dtype == np.uint32
    assert d["point_data"]["flag"].tolist() == (group == 1).astype(np.uint8).tolist()
    np.testing.assert_array_equal(d["verts"]["connectivity"], np.arange(50))
    np.testing.assert_array_equal(d["verts"]["offsets"], np.arange(1, 51))


def test_contacts_and_points(tmp_path):
    a = np.array([[0.0, 0.0], [1.0, 0.0]])
    b = np.array([[1.0, 0.0], [1.0, 1.0]])
    d = read_vtp(write_contacts(tmp_path / "c.vtp", a, b, {"normal_force": [5.0, -2.0]}))
    assert d["points"].shape == (4, 3)
    np.testing.assert_array_equal(d["lines"]["connectivity"], [0, 1, 2, 3])
    np.testing.assert_array_equal(d["lines"]["offsets"], [2, 4])
    np.testing.assert_array_equal(d["cell_data"]["normal_force"], [5.0, -2.0])
    np.testing.assert_array_equal(d["points"][3, :2], [1.0, 1.0])
    e = read_vtp(write_points(tmp_path / "e.vtp", np.zeros((0, 2)), {"mode": np.zeros(0)}))
    assert e["points"].shape == (0, 3) and len(e["point_data"]["mode"]) == 0


def test_bad_arrays(tmp_path):
    with pytest.raises(ResultsError, match="positions has 3, radii has 2"):
        write_particles(tmp_path / "p.vtp", np.zeros((3, 2)), np.ones(2))
    with pytest.raises(ResultsError, match="'force' has 2 entries, expected 3"):
        write_particles(tmp_path / "p.vtp", np.zeros((3, 2)), np.ones(3), {"force": np.ones(2)})
    with pytest.raises(ResultsError, match=r"shape \(3, 4\)"):
        write_particles(tmp_path / "p.vtp", np.zeros((3, 2)), np.ones(3), {"x": np.ones((3, 4))})
    with pytest.raises(ResultsError, match="numeric"):
        write_points(tmp_path / "p.vtp", np.zeros((1, 2)), {"s": np.array(["a"])})
    with pytest.raises(ResultsError, match=r"shape \(N, 2\)"):
        write_points(tmp_path / "p.vtp", np.zeros(4))
    assert not (tmp_path / "p.vtp").exists()


def test_series_pvd(tmp_path):
    s = Series(tmp_path, "particles")
    for i, v in enumerate([2e-3, 0.0, 1e-3]):
        write_points(tmp_path / f"p{i}.vtp", np.zeros((1, 2)))
        s.add(v, tmp_path / f"p{i}.vtp")
    entries = read_pvd(tmp_path / "particles.pvd")
    assert entries == [(0.0, "p1.vtp"), (1e-3, "p2.vtp"), (2e-3, "p0.vtp")]  # sorted by value
    root = ET.parse(tmp_path / "particles.pvd").getroot()
    assert root.get("type") == "Collection"


def test_snapshots_of_a_world(tmp_path):
    w = squeezed_world()
    run = RunFolder(tmp_path / "r")
    snaps = run.snapshots()
    files = snaps.write(w, 1.5e-4)
    pos, r, force, vel, ref = w.positions, w.radii, w.forces, w.velocities, w.contacts()
    snaps.write(w, 3e-4, label="peak")
    snaps.write(w, 2e-4, label="max", replace=True)
    w.cycle(10)
    snaps.write(w, 2.5e-4, label="max", replace=True)  # replaces the previous "max"
    assert snaps.count == 3
    with pytest.raises(ResultsError, match="needs a label"):
        snaps.write(w, 0.0, replace=True)
    assert files["particles"].name == "particles_0000.vtp"
    assert (run.root / "snapshots" / "contacts_0001_peak.vtp").exists()
    mx = read_vtp(run.root / "snapshots" / "particles_max.vtp")
    np.testing.assert_array_equal(mx["points"][:, :2], w.positions)
    p = read_vtp(files["particles"])
    assert len(p["points"]) == len(w) == 16
    np.testing.assert_array_equal(p["point_data"]["radius"], r)
    np.testing.assert_array_equal(p["point_data"]["force"][:, :2], force)
    np.testing.assert_array_equal(p["point_data"]["velocity"][:, :2], vel)
    c = read_vtp(files["contacts"])
    assert len(c["cell_data"]["normal_force"]) == len(ref["a"]) > 0
    np.testing.assert_array_equal(c["cell_data"]["normal_force"], ref["normal_force"])
    # each line joins the two discs' centres
    np.testing.assert_array_equal(c["points"][0::2, :2], pos[ref["a"]])
    np.testing.assert_array_equal(c["points"][1::2, :2], pos[ref["b"]])
    walls = read_vtp(files["walls"])
    assert len(walls["lines"]["offsets"]) == w.num_walls == 4
    for kind in ("particles", "contacts", "cracks", "walls"):
        entries = read_pvd(run.path(f"{kind}.pvd"))
        assert [v for v, _ in entries] == [1.5e-4, 2.5e-4, 3e-4]
        assert all((run.root / f).exists() for _, f in entries)


def test_snapshot_cracks(tmp_path):
    w = broken_pair()
    files = RunFolder(tmp_path / "r").snapshots().write(w, w.time)
    cr = read_vtp(files["cracks"])
    ref = w.cracks()
    assert len(cr["points"]) == 1
    np.testing.assert_array_equal(cr["points"][:, 0], ref["x"])
    assert cr["point_data"]["mode"].tolist() == [0]
    np.testing.assert_array_equal(cr["point_data"]["normal_stress"], ref["normal_stress"])


def test_contacts_carry_the_law_legend(tmp_path):
    # The law codes' names travel in the file as a VTK string array of field data: each name's
    # bytes and a NUL, behind the block's size, as vtkXMLWriter writes a vtkStringArray.
    names = ("rock", "platen", "joint")
    run = RunFolder(tmp_path / "run")
    files = run.snapshots(law_names=names).write(squeezed_world(), 0.0)
    c = read_vtp(files["contacts"])
    assert c["field_data"] == {"law_names": list(names)}
    assert set(c["cell_data"]["law"]) <= set(range(len(names)))
    root = ET.parse(files["contacts"]).getroot()
    array = root.find("PolyData/FieldData/DataArray")
    assert (array.get("type"), array.get("NumberOfTuples")) == ("String", "3")
    # Without a legend there is no field data.
    plain = RunFolder(tmp_path / "plain").snapshots().write(squeezed_world(), 0.0)
    assert read_vtp(plain["contacts"])["field_data"] == {}
