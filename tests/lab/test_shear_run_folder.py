"""A direct shear run folder others can trust and read: file permissions under the umask, a
report.html that stands alone, bond and crack counts under one definition, the summary's
measured values, and docs/results.md naming exactly the files and columns the folder holds.
One short run on the fast tier's 20 x 12 mm box (0.25 mm of shear)."""

import fnmatch
import math
import os
import re
import shutil
import stat
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from shear_configs import SMALL, config

from jointlab.engine import World
from jointlab.lab.shear import run as shear
from jointlab.lab.shear.run import run_shear
from jointlab.results.vtk import read_vtp
from jointlab.specimen.jointed import LAW_NAMES

DOCS = Path(__file__).resolve().parents[2] / "docs" / "results.md"
MU, SIGMA = 0.5, 1e6


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    out = tmp_path_factory.mktemp("run_folder") / "run"
    old = os.umask(0o022)
    try:
        cfg = config(
            specimen=SMALL,
            shearing={"displacement": "0.25 mm", "snapshots_at": ["0.1 mm"], "circles": 2},
        )
        summary = run_shear(cfg, out, progress=False)
    finally:
        os.umask(old)
    return out, summary, pd.read_csv(out / "history.csv")


def test_every_output_is_readable_by_others(folder):
    out, _, _ = folder
    files = [p for p in out.rglob("*") if p.is_file()]
    assert len(files) > 25
    modes = {p.relative_to(out).as_posix(): stat.S_IMODE(p.stat().st_mode) for p in files}
    assert {k: oct(m) for k, m in modes.items() if m != 0o644} == {}


class Refs(HTMLParser):
    def __init__(self):
        super().__init__()
        self.img, self.refs, self.tags = [], [], []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        a = dict(attrs)
        if tag == "img":
            self.img.append(a.get("src", ""))
        for name in ("href", "src", "data", "srcset", "poster"):
            if name in a and tag != "img":
                self.refs.append((tag, name, a[name]))


def test_report_stands_alone(folder, tmp_path):
    out, _, _ = folder
    alone = tmp_path / "mailed"
    alone.mkdir()
    shutil.copy(out / "report.html", alone / "report.html")
    html = (alone / "report.html").read_text()
    refs = Refs()
    refs.feed(html)
    # Every figure is inside the page; nothing else is referred to.
    assert len(refs.img) == len(list(out.glob("*.png"))) == 8
    assert all(src.startswith("data:image/png;base64,") for src in refs.img)
    assert refs.refs == []
    assert not {"script", "link", "iframe", "object"} & set(refs.tags)
    assert "url(" not in html and "@import" not in html


def _text(html: str) -> str:
    return re.sub(r"\s+", " ", re.sub(r"<[^>]+>", " ", html))


def test_report_opens_with_the_headline_and_shows_units(folder):
    out, s, _ = folder
    html = (out / "report.html").read_text()
    text = _text(html)
    # Headline (peak, criteria, residual, sign convention), then the curves, then the table,
    # then the config.
    order = [
        text.index("Peak shear stress"),
        text.index("Patton at that sigma_n"),
        text.index("Residual shear stress"),
        text.index("(measured - criterion) / criterion"),
    ]
    assert order == sorted(order)
    assert order[-1] < html.index("<img") < html.index("<h2>Summary") < html.index("Resolved")
    assert f"{s['peak_shear_stress_pa'] / 1e6:.4g} MPa" in text
    # Units in the unit column: mm/s, %, MPa.
    v = s["shear_velocity_m_per_s"] * 1e3
    assert f"shear velocity {v:.4g} mm/s shear_velocity_m_per_s" in text
    assert f"broken bond fraction {100 * s['broken_bond_fraction']:.4g} %" in text
    assert "normal stress set 1 MPa normal_stress_set_pa" in text
    # The config in its own units, as a config file writes them.
    config = html[html.index("Resolved config") :]
    assert "stress = &#34;1 MPa&#34;" in config
    assert "pb_fa = &#34;30 deg&#34;" in config
    assert "displacement = &#34;0.25 mm&#34;" in config


def test_bonds_and_cracks_agree(folder):
    out, s, h = folder
    cracks = pd.read_csv(out / "cracks.csv")
    assert s["cracks_tension"] == int((cracks["mode"] == 0).sum())
    assert s["cracks_shear"] == int((cracks["mode"] == 1).sum())
    broken = s["cracks_tension"] + s["cracks_shear"]
    assert s["broken_bond_fraction"] == broken / s["bonds"]
    # The history's last row is the summary's, under the same definition.
    last = h.iloc[-1]
    assert last["cracks_tension"] + last["cracks_shear"] == broken
    assert last["broken_bond_fraction"] == s["broken_bond_fraction"]
    # The cut removed the bonds across the planar joint: neither bonds nor cracks.
    assert s["bonds_cut_by_joint"] > 0


def test_summary_holds_measured_values(folder):
    _, s, h = folder
    assert s["inertial_number_set"] == pytest.approx(5e-5, rel=1e-12)
    v = np.polyfit(h.time_s, h.shear_displacement_m, 1)[0]
    measured = v * math.sqrt(2650.0 / h.normal_stress_pa.mean()) / 10
    assert s["inertial_number"] == pytest.approx(measured, rel=1e-12)
    assert s["inertial_number"] == pytest.approx(5e-5, rel=0.05)
    k = int(h.shear_stress_pa.idxmax())
    assert s["normal_stress_at_peak_pa"] == h.normal_stress_pa[k]
    assert s["peak_at_end"] == (k == len(h) - 1)
    # Patton (a level planar joint: mu sigma_n) at the normal stress of the peak and at sigma_n0.
    assert s["patton_peak_shear_stress_pa"] == pytest.approx(MU * h.normal_stress_pa[k], rel=1e-12)
    assert s["patton_peak_shear_stress_at_sigma_n0_pa"] == pytest.approx(MU * SIGMA, rel=1e-12)
    assert s["normal_stress_set_pa"] == SIGMA
    # The discs as made: genesis scales every radius by common factors (the porosity, the
    # locked-in stress), and a floater grows to at most 1.2 (the default factor) times the
    # configured r_max, an absolute cap. BASE's range (SMALL changes only the box): 0.4-0.66 mm.
    assert 0 < s["radius_min_m"] < s["radius_max_m"] <= 1.2 * 0.66e-3 * (1 + 1e-12)
    assert s["radius_max_m"] / s["radius_min_m"] <= 1.2 * 0.66 / 0.4


def _documented(section: str) -> list[str]:
    """The backticked names in the first column of the tables under ``section`` (up to the
    next heading or paragraph)."""
    doc = DOCS.read_text()
    start = doc.index(section)
    names = []
    for line in doc[start:].splitlines()[1:]:
        if line.startswith("#") or (names and not line.startswith("|") and line.strip()):
            break
        if line.startswith("| `"):
            names += re.findall(r"`([^`]+)`", line.split("|")[1])
    return names


def test_docs_name_exactly_the_columns(folder):
    _, _, h = folder
    documented = _documented("the columns. Empty cells") + _documented("Direct shear adds")
    pattern = {d: re.compile("^" + d.replace("K", r"\d+", 1) + "$") for d in documented}
    undocumented = [c for c in h.columns if not any(p.match(c) for p in pattern.values())]
    assert undocumented == []
    # tilt_rad is written only with box.upper_rotation, which this run does not use.
    missing = [d for d, p in pattern.items() if not any(p.match(c) for c in h.columns)]
    assert missing == ["tilt_rad"]


def test_docs_name_exactly_the_files(folder):
    out, _, _ = folder
    doc = DOCS.read_text()
    rows = re.findall(r"^\| `([^`]+)` \|.*\| ([^|]+) \|$", doc[doc.index("## Layout") :], re.M)
    ours = [f for f, by in rows if by.strip() in ("every test", "direct shear")]
    files = [p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file()]
    assert [f for f in files if not any(fnmatch.fnmatchcase(f, g) for g in ours)] == []
    # checkpoint/ is there only while a run is unfinished.
    absent = [g for g in ours if not any(fnmatch.fnmatchcase(f, g) for f in files)]
    assert absent == ["checkpoint/"]
    # The names the text gives as examples are names this run wrote.
    assert {"snapshots/particles_0000_u0.1mm.vtp", "snapshots/particles_peak.vtp"} <= set(files)


def test_contacts_name_their_law_codes(folder):
    out, _, _ = folder
    c = read_vtp(out / "snapshots" / "contacts_peak.vtp")
    assert c["field_data"]["law_names"] == list(LAW_NAMES)
    # Rock contacts inside the blocks and smooth joints across the planar joint.
    assert set(c["cell_data"]["law"]) == {LAW_NAMES.index("rock"), LAW_NAMES.index("joint")}


def test_law_names_are_the_worlds_own_order():
    # World.define_law gives a defined name its index back (redefining it, here on a copy of
    # the specimen): every law the jointed specimen has sits where LAW_NAMES says.
    cfg = config(specimen=SMALL)
    js = shear.build_jointed_specimen(cfg.specimen, cfg.material, cfg.joint, threads=1)
    world = World.from_bytes(js.world.to_bytes())
    laws = {
        "rock": cfg.material.rock_law(),
        "platen": cfg.material.platen_law(),
        "joint": cfg.joint.law.engine_law(),
    }
    assert {name: law.define(world, name) for name, law in laws.items()} == {
        name: LAW_NAMES.index(name) for name in laws
    }


def test_docs_name_exactly_the_summary_keys(folder):
    _, s, _ = folder
    doc = (DOCS.parent / "shear.md").read_text()
    table = doc[doc.index("## summary.json") : doc.index("## Figures and report")]
    documented = [
        name
        for line in table.splitlines()
        if line.startswith("| `")
        for name in re.findall(r"`([^`]+)`", line.split(" | ")[0])
    ]
    assert sorted(set(s) - set(documented)) == []
    assert sorted(set(documented) - set(s)) == []
