"""Brazilian, direct tension and biaxial tests on small specimens: the fast tier's (a 18 mm disc,
a 12 x 24 mm rectangle) and, in the validation tier, larger ones (30 mm, 20 x 40 mm)."""

import json
import math

import numpy as np
import pandas as pd
import pytest
from pydantic import ValidationError
from reports import check_report
from specimens import MATERIAL, SIZES, build, copy, material, packing, sizes

from jointlab.errors import JointlabError
from jointlab.lab.platen.biaxial import BiaxialConfig, confine_and_load, fit_principal, run_biaxial
from jointlab.lab.platen.brazilian import BrazilianConfig, run_brazilian
from jointlab.lab.platen.tension import TensionConfig, pull
from jointlab.lab.platen.tension import summarize as tension_summary

FAST = {"strain_rate": 1.0, "sample_every": 100}
DIAMETER = {"small": 0.018, "base": 0.03}


@pytest.fixture(scope="module", params=sizes())
def size(request):
    return request.param


def test_brazilian(size, tmp_path):
    d = DIAMETER[size]
    cfg = BrazilianConfig(
        specimen=packing(shape="disc", width=None, height=None, diameter=d),
        material=material(),
        loading=FAST,
    )
    s = run_brazilian(cfg, tmp_path / "bz", progress=False)
    h = pd.read_csv(tmp_path / "bz" / "history.csv")
    # sigma_t = 2 F / (pi D t) with t = 1 m, at the peak force.
    assert s["tensile_strength_pa"] == pytest.approx(
        2 * h["platen_force_n_per_m"].max() / (math.pi * d), rel=1e-12
    )
    # Some tensile strength, below the bonds' own strength (a section cannot carry more than
    # the bonds crossing it, and they cover at most its length).
    assert 0.05 * MATERIAL["pb_ten"] < s["tensile_strength_pa"] < MATERIAL["pb_ten"]
    assert s["cracks_tension"] > 0
    assert json.loads((tmp_path / "bz" / "summary.json").read_text())["tensile_strength_pa"]
    check_report(tmp_path / "bz", "tensile strength", 'pb_ten = "4 MPa"')
    assert s["broken_bond_fraction"] == (s["cracks_tension"] + s["cracks_shear"]) / s["bonds"]


def test_brazilian_needs_a_disc():
    with pytest.raises(ValidationError, match="must be 'disc'"):
        BrazilianConfig(specimen=packing(), material=material())


@pytest.fixture(scope="module")
def rect(size):
    return build(SIZES[size])


def test_direct_tension_bonded_and_unbonded(size, rect):
    cfg = TensionConfig(specimen=packing(**SIZES[size]), material=material(), loading=FAST)
    bonded = copy(rect)
    sb = tension_summary(cfg, bonded, pull(cfg, bonded, progress=False))
    # Bound as for the Brazilian test; and tension failure is by tensile cracks.
    assert 0.05 * MATERIAL["pb_ten"] < sb["tensile_strength_pa"] < MATERIAL["pb_ten"]
    assert sb["cracks_tension"] > sb["cracks_shear"]
    from jointlab.specimen import build_specimen

    loose = build_specimen(packing(**SIZES[size]), material(), bonded=False)
    assert loose.bonds == 0
    su = tension_summary(cfg, loose, pull(cfg, loose, progress=False))
    # Without bonds nothing carries tension: only the grips' own inertia and the locked-in
    # stress relaxing show up, far below 1% of the bonded strength (measured 4e-18 of it on the
    # small specimen, whose bonded strength is 1.58 MPa with 12 tensile cracks and no shear
    # crack).
    assert su["tensile_strength_pa"] < 0.01 * sb["tensile_strength_pa"]


def test_biaxial_peaks_rise_with_confinement(size, rect):
    cfg = BiaxialConfig(
        specimen=packing(**SIZES[size]),
        material=material(),
        loading=FAST,
        confining_stresses=[2e5, 1e6],
    )
    peaks = []
    for s3 in cfg.confining_stresses:
        spec = copy(rect)
        run = confine_and_load(cfg, spec, s3, progress=False)
        stress = run.array("axial_stress_pa")
        peaks.append(stress.max())
        # The side servos held the confinement while the platens loaded up to the peak. The
        # servo is proportional (v = G error), so while the specimen widens at a steady rate v
        # it trails by error = v / G = v k_sum dt / (alpha A): measured here 0.9% on average and
        # 3.6% at worst at 0.2 MPa (as cracking starts before the peak; 0.9% and 2.8% before the
        # genesis' floater fallback, 1.0% and 5.9% when this was written; 0.5% and 7.1% at 0.2 MPa
        # on the small specimen, 0.1% and 1.5% at 1 MPa). Bounds: 2% mean, 8% worst. After
        # the peak a failing specimen dilates in bursts the servo chases; not judged there.
        before_peak = slice(0, int(np.argmax(stress)) + 1)
        error = np.abs(run.array("confining_stress_measured_pa")[before_peak] / s3 - 1)
        assert error.mean() < 0.02 and error.max() < 0.08, (error.mean(), error.max())
    assert peaks[1] > peaks[0]


def test_biaxial_run_folder(size, tmp_path):
    cfg = BiaxialConfig(
        specimen=packing(**SIZES[size]),
        material=material(),
        loading=FAST,
        confining_stresses=["0.2 MPa", "1 MPa"],
    )
    s = run_biaxial(cfg, tmp_path / "bx", progress=False)
    assert {"cohesion_pa", "friction_angle_deg", "mohr_coulomb_r2"} <= set(s)
    assert (tmp_path / "bx" / "peaks.csv").is_file()
    assert (tmp_path / "bx" / "envelope.png").is_file()


def test_mohr_coulomb_principal_fit_is_exact():
    c, phi = 3e6, math.radians(35)
    s3 = np.array([0.0, 1e6, 2e6, 5e6])
    s1 = 2 * c * math.cos(phi) / (1 - math.sin(phi)) + s3 * (1 + math.sin(phi)) / (
        1 - math.sin(phi)
    )
    fit = fit_principal(s3, s1)
    assert fit.cohesion == pytest.approx(c, rel=1e-9)
    assert fit.friction_angle_deg == pytest.approx(35.0, rel=1e-9)
    assert fit.r2 == pytest.approx(1.0)
    with pytest.raises(JointlabError, match="two or more"):
        fit_principal([1e6], [5e6])
