"""The smooth joint's mobilised start in the config (``joint.law.sj_shear_start``): "unloaded"
(PFC's) keeps the engine's parameters as they were, "mobilised" (the default where sj_ks > 0:
tests/specimen/test_joint_closure_config.py) maps to the engine's ``sj_mob = True``, and bad values
are errors naming the field."""

import numpy as np
import pydantic
import pytest

from jointlab.engine import EngineError, World
from jointlab.specimen.joint_config import SmoothJointConfig

LAW = {"sj_kn": "11.6 GPa/m", "sj_ks": "4.5 GPa/m", "sj_fric": 0.7}


def test_unloaded_passes_the_flag_off():
    law = SmoothJointConfig(**LAW, sj_shear_start="unloaded")
    assert law.engine_law().engine_params()["sj_mob"] is False


def test_mobilised_maps_to_sj_mob_and_the_engine_takes_it():
    params = SmoothJointConfig(**LAW, sj_shear_start="mobilised").engine_law().engine_params()
    assert params["sj_mob"] is True
    w = World(np.zeros((1, 2)), np.full(1, 1e-3), 2650.0)
    w.define_law("joint", "smooth_joint", **params)
    with pytest.raises(EngineError, match="sj_mob"):
        w.define_law("bad", "smooth_joint", **(params | {"sj_mob": 0.5}))


def test_bad_values_name_the_field():
    with pytest.raises(pydantic.ValidationError, match="sj_shear_start"):
        SmoothJointConfig(**LAW, sj_shear_start="full")
    with pytest.raises(pydantic.ValidationError, match="sj_ks > 0"):
        SmoothJointConfig(**(LAW | {"sj_ks": 0}), sj_shear_start="mobilised")
