"""jointlab.laws: one model per engine law, tagged by the engine's kind name, and the one place
in the package that defines a law in a world."""

import math
from pathlib import Path

import numpy as np
import pytest
from pydantic import TypeAdapter, ValidationError

from jointlab import laws
from jointlab.engine import LAW_KINDS, EngineError, World

PACKAGE = Path(__file__).parents[1] / "python" / "jointlab"


def world() -> World:
    return World(np.array([[0.0, 0.01], [0.02, 0.01]]), np.array([0.01, 0.01]), 2650.0)


def test_one_model_per_engine_law():
    models = [laws.LinearLaw, laws.ParallelBondLaw, laws.SmoothJointLaw]
    assert sorted(m.model_fields["kind"].default for m in models) == sorted(LAW_KINDS)


def test_the_union_is_told_apart_by_kind():
    adapter = TypeAdapter(laws.Law)
    law = adapter.validate_python({"kind": "smooth_joint", "sj_kn": 1e10, "sj_geom": True})
    assert isinstance(law, laws.SmoothJointLaw) and law.sj_geom is True
    assert isinstance(adapter.validate_python({"kind": "linear", "kn": 1.0}), laws.LinearLaw)
    with pytest.raises(ValidationError, match="kind"):
        adapter.validate_python({"kind": "hertz", "kn": 1.0})
    with pytest.raises(ValidationError, match="pb_ten"):
        adapter.validate_python({"kind": "linear", "kn": 1.0, "pb_ten": 1e6})  # not its own


def test_engine_params_are_si_radians_and_booleans_as_the_engine_takes_them():
    law = laws.SmoothJointLaw(sj_kn=1e10, sj_ks=5e9, sj_da=math.radians(10), sj_mob=True)
    p = law.engine_params()
    assert p["sj_da"] == math.radians(10)  # passed as it is: no conversion at the boundary
    assert p["sj_mob"] is True and p["sj_geom"] is False
    assert "sj_ten" not in p and "kind" not in p  # unset parameters keep the engine's default
    bond = laws.ParallelBondLaw(emod=1e9, pb_emod=1e9, pb_ten=1e6, pb_coh=1e6, pb_fa=math.pi / 6)
    assert bond.engine_params()["pb_fa"] == math.pi / 6
    w = world()
    law.define(w, "joint")
    bond.define(w, "rock")


def test_the_engine_refuses_a_flag_as_a_number_and_an_angle_in_degrees():
    w = world()
    with pytest.raises(EngineError, match="sj_mob.*true or false"):
        w.define_law("j", "smooth_joint", sj_kn=1e10, sj_ks=5e9, sj_mob=1.0)
    with pytest.raises(EngineError, match="sj_kn.*number"):
        w.define_law("j", "smooth_joint", sj_kn=True)
    # 30 read as radians is beyond 90 degrees: the message gives both units.
    with pytest.raises(EngineError, match=r"pb_fa.*rad.*deg"):
        w.define_law("b", "linear_pbond", kn=1e6, pb_kn=1e9, pb_ten=1e6, pb_coh=1e6, pb_fa=30.0)


def test_define_puts_the_law_in_the_world():
    w = world()
    assert laws.LinearLaw(kn=1e6, ks=5e5, fric=0.5).define(w, "rock") == 0
    assert laws.SmoothJointLaw(sj_kn=1e10, sj_ks=5e9, sj_fric=0.3).define(w, "joint") == 1
    with pytest.raises(EngineError, match="linear.kn"):
        laws.LinearLaw(kn=-1.0).define(w, "bad")


def test_only_laws_py_defines_a_law():
    # A law's kind name meets World.define_law in one place, so a new law needs its model
    # here and nowhere else in the package.
    calls = [
        str(p.relative_to(PACKAGE))
        for p in PACKAGE.rglob("*.py")
        if "define_law(" in p.read_text() and p.name != "laws.py"
    ]
    assert calls == []
