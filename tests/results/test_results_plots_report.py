"""PNG plots are real images of a sensible size; report.html shows the summary grouped, with
units, and holds its figures (it links to nothing)."""

import base64
import re
import struct
from html.parser import HTMLParser

import numpy as np
import pytest
from worlds_for_results import broken_pair, squeezed_world

from jointlab.results import ResultsError, RunFolder, plots
from jointlab.results.report import write_report

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def png_size(path):
    data = path.read_bytes()
    assert data[:8] == PNG_MAGIC, f"{path} is not a PNG"
    width, height = struct.unpack(">II", data[16:24])
    return width, height, len(data)


def assert_image(path, min_px=300, max_px=3000):
    w, h, n = png_size(path)
    assert min_px <= w <= max_px and min_px // 2 <= h <= max_px, (w, h)
    assert n > 5000  # more than an empty canvas


@pytest.fixture
def shear_data():
    u = np.linspace(0, 5e-3, 200)
    tau = 1.2e6 * (1 - np.exp(-u / 5e-4)) * (1 + 0.3 * np.exp(-(((u - 1e-3) / 5e-4) ** 2)))
    dn = 2e-4 * np.tanh(u / 1e-3)
    return u, tau, dn


def test_curves_and_two_axes(tmp_path, shear_data):
    u, tau, dn = shear_data
    p = plots.curves(
        tmp_path / "shear.png",
        u,
        {"shear stress": tau, "other": (u[:50], tau[:50] * 0.5)},
        xlabel="Shear displacement",
        ylabel="Shear stress",
        marks={"Barton peak": 1.4e6, "undefined": float("nan")},
        points={"peak": (u[tau.argmax()], tau.max())},
        title="CNL 1 MPa",
    )
    assert_image(p)
    q = plots.two_axes(
        tmp_path / "two.png",
        u,
        {"shear stress": tau},
        {"normal displacement": dn},
        xlabel="Shear displacement",
        left_label="Shear stress",
        right_label="Normal displacement",
        marks={"Barton peak": 1.4e6},
    )
    assert_image(q)
    with pytest.raises(ResultsError, match="series 'bad'.*x has 200, y has 3"):
        plots.curves(tmp_path / "x.png", u, {"bad": [1, 2, 3]}, xlabel="u", ylabel="t")
    with pytest.raises(ResultsError, match="unknown display unit"):
        plots.curves(tmp_path / "x.png", u, {"a": tau}, xlabel="u", ylabel="t", yunit="psi")
    assert not (tmp_path / "x.png").exists()


def test_force_chains_and_crack_map(tmp_path):
    w = squeezed_world()
    c = w.contacts()
    fn = c["normal_force"].copy()
    fn[0] = -abs(fn[0])  # one tension contact, to draw both colours
    p = plots.force_chains(
        tmp_path / "chains.png", w.positions, w.radii, c["a"], c["b"], fn, walls=w.wall_segments
    )
    assert_image(p)
    with pytest.raises(ResultsError, match="a has .*normal_force has 1"):
        plots.force_chains(tmp_path / "x.png", w.positions, w.radii, c["a"], c["b"], fn[:1])
    with pytest.raises(ResultsError, match="indices"):
        plots.force_chains(tmp_path / "x.png", w.positions, w.radii, [0], [99], [1.0])
    with pytest.raises(ResultsError, match="positions has 16, radii has 2"):
        plots.force_chains(tmp_path / "x.png", w.positions, w.radii[:2], [], [], [])
    pair = broken_pair()
    q = plots.crack_map(tmp_path / "cracks.png", pair.positions, pair.radii, pair.cracks())
    assert_image(q)
    # a cracks.csv-style table without a, b draws points
    table = {"x_m": [0.0, 1e-3], "y_m": [0.0, 0.0], "mode": [0, 1]}
    assert_image(plots.crack_map(tmp_path / "c2.png", w.positions, w.radii, table))
    with pytest.raises(ResultsError, match="needs x, y and mode"):
        plots.crack_map(tmp_path / "x.png", w.positions, w.radii, {"x": [0.0]})


def test_bounds_keep_a_lost_disc_out_of_the_picture(tmp_path, monkeypatch):
    # Two discs in a 10 mm box and one 100 mm away: with the box as bounds the view is the box.
    pos = np.array([[2e-3, 2e-3], [8e-3, 8e-3], [100e-3, 5e-3]])
    r = np.full(3, 1e-3)
    seen = {}
    real = plots._save

    def save(fig, path):
        seen["xlim"] = fig.axes[0].get_xlim()
        return real(fig, path)

    monkeypatch.setattr(plots, "_save", save)
    cracks = {"x": [5e-3], "y": [5e-3], "mode": [0]}
    plots.crack_map(tmp_path / "c.png", pos, r, cracks, bounds=((0, 0), (10e-3, 10e-3)))
    assert seen["xlim"][1] < 11.0  # mm: the box and a 5% pad, not 101 mm
    plots.crack_map(tmp_path / "d.png", pos, r, cracks)
    assert seen["xlim"][1] > 100.0


def test_profile(tmp_path):
    x = np.linspace(0, 0.1, 400)
    y = 1e-3 * np.sin(40 * x)
    assert_image(plots.profile(tmp_path / "profile.png", x, y, others=[("lower", x, y - 1e-4)]))


class Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.img, self.href = [], []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img":
            self.img.append(a["src"])
        if "href" in a:
            self.href.append(a["href"])


def test_report(tmp_path, shear_data):
    u, tau, dn = shear_data
    run = RunFolder(tmp_path / "run")
    run.write_config({"test": "shear", "normal_stress_pa": 1e6, "box": {"width_m": 0.1}})
    run.write_provenance(seed=3, threads=1)
    with run.history() as h:
        for a, b in zip(u[:10], tau[:10], strict=True):
            h.append({"shear_displacement_m": a, "shear_stress_pa": b})
    summary = {
        "peak_shear_stress_pa": 1.234e6,
        "shear_displacement_at_peak_m": 1.1e-3,
        "peak_dilation_angle_deg": 8.5,
        "particles": 1200,
        "residual_shear_stress_pa": None,
        "shear_velocity_m_per_s": 3.885e-2,
        "broken_bond_fraction": 0.0125,
        "note": "<b>not html</b>",
    }
    run.write_summary(summary)
    plots.curves(run.path("shear.png"), u, {"tau": tau}, xlabel="u", ylabel="tau")
    run.snapshots().write(squeezed_world(), 0.0)
    with pytest.warns(UserWarning, match="missing.png"):
        path = write_report(
            run,
            "Direct shear <CNL>",
            figures=[
                ("Shear stress against shear displacement", "shear.png"),
                ("x", "missing.png"),
            ],
            tables=[("History", "history.csv")],
        )
    html = path.read_text()
    parser = Links()
    parser.feed(html)
    # The figure is in the page, bit for bit; the page links to nothing.
    assert len(parser.img) == 1 and parser.href == []
    prefix = "data:image/png;base64,"
    assert parser.img[0].startswith(prefix)
    assert base64.b64decode(parser.img[0][len(prefix) :]) == run.path("shear.png").read_bytes()
    # The files are named as text, to be found beside the page.
    for name in ("history.parquet", "particles.pvd", "config.toml", "provenance.json"):
        assert f"<code>{name}</code>" in html
    # Without a headline of its own the strength group leads; then the figures, the summary
    # grouped by meaning with display units; SI keys kept; no HTML injection.
    assert html.index('<table class="headline">') < html.index("<img") < html.index("<h2>Summary")
    assert re.search(r"peak shear stress</td><td[^>]*>1\.234</td><td>MPa", html)
    assert re.search(r"shear displacement at peak</td><td[^>]*>1\.1</td><td>mm", html)
    assert re.search(r"shear velocity</td><td[^>]*>38\.85</td><td>mm/s", html)
    assert re.search(r"broken bond fraction</td><td[^>]*>1\.25</td><td>%", html)
    groups = re.findall(r'<th colspan="4">([^<(]+)', html)
    assert groups[0] == "Strength" and groups[-1] == "Other"
    assert "1,200" in html and "&lt;b&gt;not html&lt;/b&gt;" in html
    assert "Direct shear &lt;CNL&gt;" in html
    assert "normal_stress_pa = 1000000.0" in html  # the resolved config, as written
    assert "git_revision" in html and "missing figure: missing.png" in html
    # the report also works on a bare path and an explicit config dict
    write_report(run.root, "again", summary={}, config={"a": 1, "b": None})
    assert "a = 1" in run.path("report.html").read_text()
