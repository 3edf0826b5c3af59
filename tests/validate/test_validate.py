"""jointlab validate: the rules that pass or fail a case, the measures on histories whose
answers are known by hand, and the suite's folder (reuse, files, a report that stands alone),
with the lab runs replaced by synthetic histories so no physics runs here."""

import json
import math

import numpy as np
import pandas as pd
import pytest

from jointlab.specimen.joint_config import SmoothJointConfig
from jointlab.validate import cases, measures, suite
from jointlab.validate import runs as r


def history(u, tau, sn, target=None, dn=None) -> pd.DataFrame:
    u = np.asarray(u, float)
    return pd.DataFrame(
        {
            "shear_displacement_m": u,
            "shear_stress_pa": tau,
            "normal_stress_pa": sn,
            "normal_stress_target_pa": sn if target is None else target,
            "normal_displacement_m": np.zeros_like(u) if dn is None else dn,
        }
    )


def check(expected, rule, tol) -> cases.Check:
    return cases.Check("c", "g", "run", lambda h, s: 0.0, expected, rule, tol, "hand")


def test_rules():
    assert check(1.0, "rel", 0.05).passed(1.049, 1.0)
    assert not check(1.0, "rel", 0.05).passed(1.051, 1.0)
    assert check(0.0, "abs", 0.02).passed(0.019, 0.0) and not check(0.0, "abs", 0.02).passed(
        0.021, 0.0
    )
    assert check(1.0, "at_most", 0.05).passed(0.5, 1.0)
    assert not check(1.0, "at_most", 0.05).passed(1.06, 1.0)
    assert check(2.0, "at_least", 0.0).passed(2.0, 2.0)
    assert not check(2.0, "at_least", 0.0).passed(1.99, 2.0)
    # A number that could not be measured fails rather than passes.
    assert not check(1.0, "rel", 0.05).passed(math.nan, 1.0)


def test_measures_by_hand():
    u = np.linspace(0, 2e-3, 21)
    # tau rises to 0.7 MPa at 1 mm, then holds; sigma_n 1 MPa: past 1 mm tau / (mu sigma_n) = 1.
    tau = np.minimum(u / 1e-3, 1.0) * 0.7e6
    h = history(u, tau, np.full(u.size, 1e6), dn=0.2 * u)
    assert measures.sliding_ratio(h, 0.7, 1e-3) == pytest.approx(1.0, rel=1e-12)
    assert measures.peak_ratio(h, 0.7e6) == pytest.approx(1.0, rel=1e-12)
    assert measures.dilation_rate(h, 0.5e-3) == pytest.approx(0.2, rel=1e-9)
    # CNL: 1.01 MPa against a 1 MPa target is 1%.
    sn = np.full(u.size, 1e6)
    sn[5] = 1.01e6
    assert measures.servo_error(history(u, tau, sn, target=np.full(u.size, 1e6))) == (
        pytest.approx(0.01, rel=1e-9)
    )
    # CNS: the target sweeps 1 -> 1.2 MPa; a 4 kPa miss is 2% of that range.
    target = 1e6 + 1e8 * u
    sn = target.copy()
    sn[10] += 4e3
    assert measures.servo_error(history(u, tau, sn, target=target)) == pytest.approx(0.02, rel=1e-9)


def test_case_table_has_every_group_and_no_smooth_joint_option():
    lab, checks = cases.all_cases("full", quick=False)
    groups = {c.group for c in checks}
    assert {"planar sliding", "planar peak", "saw-tooth", "CNS", "dilation angle"} <= groups
    assert {"closure", "soft gypsum joint", "servo"} <= groups
    # 2 stiffnesses x 3 friction coefficients x 3 stresses x 2 methods.
    assert sum(c.group == "planar sliding" for c in checks) == 36
    names = [run.name for run in lab]
    assert len(names) == len(set(names))
    assert {c.run for c in checks} <= set(names)
    options = {"sj_formulation", "sj_closure", "sj_shear_start", "sj_sections"}
    for run in lab:  # the defaults: no run sets a smooth-joint option
        law = run.config.joint.law
        # JSON mode: angles keep their unit (a plain dump's radians would read as degrees).
        bare = law.model_dump(mode="json", exclude=options)
        assert SmoothJointConfig(**bare) == law, run.name


def fake_run(run: r.LabRun, folder, threads, progress):
    """A finished run folder whose history slides at exactly mu sigma_n."""
    folder.mkdir(parents=True)
    u = np.linspace(0, 1e-3, 11)
    h = history(u, np.full(u.size, 0.7e6), np.full(u.size, 1e6))
    h["joint_closure_m"] = u
    h["joint_normal_stress_pa"] = 1e6
    h.to_csv(folder / "history.csv", index=False)
    (folder / "summary.json").write_text(json.dumps({"set_law_max_deviation_fraction": 0.5}))
    (folder / suite.MARK).write_text(json.dumps(suite._fingerprint(run)))


def test_suite_writes_the_folder_and_reuses_finished_runs(tmp_path, monkeypatch):
    lab, _ = cases.all_cases("quick", quick=True)
    calls = []
    monkeypatch.setattr(suite, "_run", lambda *a: calls.append(a[0].name) or fake_run(*a))
    s = suite.run_validation(tmp_path / "v", quick=True, echo=lambda *_: None)
    assert calls == [run.name for run in lab] and s["runs_reused"] == 0
    table = pd.read_csv(tmp_path / "v" / "cases.csv")
    assert len(table) == s["cases"] and s["passed"] + s["failed"] == s["cases"]
    planar = table[table.group == "planar sliding"]
    assert planar.passed.all() and planar.measured.to_numpy() == pytest.approx(1.0)
    # The closure case reads 50% off its law: fails.
    assert not table[table.group == "closure"].passed.any()
    html = (tmp_path / "v" / "report.html").read_text()
    assert html.count("data:image/png;base64,") == len(lab)
    # Every figure is embedded: no reference to a file beside the report.
    assert 'src="data:' in html and 'src="runs' not in html and '.png"' not in html
    calls.clear()
    s = suite.run_validation(tmp_path / "v", quick=True, echo=lambda *_: None)
    assert calls == [] and s["runs_reused"] == len(lab)


def test_bad_threads_is_a_clear_error(tmp_path):
    with pytest.raises(suite.ValidationError, match="threads"):
        suite.run_validation(tmp_path, threads=0)
