"""The smooth joint's closure mode in the config (``joint.law.sj_closure``): the default,
"geometric", maps to the engine's ``sj_geom = True`` (a cut joint's reference surfaces:
tests/specimen/test_cut_joints.py); PFC's "incremental" keeps ``sj_geom = False``."""

import numpy as np
import pydantic
import pytest

from jointlab.engine import EngineError, World
from jointlab.specimen.joint_config import SmoothJointConfig

LAW = {"sj_kn": "11.6 GPa/m", "sj_ks": "4.5 GPa/m", "sj_fric": 0.7}


def test_pfcs_incremental_closure_passes_the_flag_off():
    law = SmoothJointConfig(**LAW, sj_closure="incremental")
    assert law.engine_law().engine_params()["sj_geom"] is False


def test_default_is_geometric_and_the_engine_takes_it():
    assert SmoothJointConfig(**LAW).sj_closure == "geometric"
    params = SmoothJointConfig(**LAW).engine_law().engine_params()
    assert params["sj_geom"] is True
    w = World(np.zeros((1, 2)), np.full(1, 1e-3), 2650.0)
    w.define_law("joint", "smooth_joint", **params)
    with pytest.raises(EngineError, match="sj_geom"):
        w.define_law("bad", "smooth_joint", **(params | {"sj_geom": 2.0}))


def test_unknown_closure_mode_is_a_validation_error():
    with pytest.raises(pydantic.ValidationError, match="sj_closure"):
        SmoothJointConfig(**LAW, sj_closure="absolute")
