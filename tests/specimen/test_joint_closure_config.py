"""The smooth joint's closure mode in the config (``joint.law.sj_closure``): the default,
"geometric", maps to the engine's ``sj_geom = True`` (a cut joint's reference surfaces:
tests/specimen/test_cut_joints.py); PFC's "incremental" keeps ``sj_geom = False``."""

import numpy as np
import pydantic
import pytest

from jointlab.engine import EngineError, World
from jointlab.specimen.joint_config import SmoothJointConfig

LAW = {"sj_kn": "11.6 GPa/m", "sj_ks": "4.5 GPa/m", "sj_fric": 0.7}


def test_the_incremental_closure_passes_the_flag_off():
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


def test_the_default_formulation_is_geometric_and_mobilised():
    law = SmoothJointConfig(**LAW)
    assert (law.sj_formulation, law.sj_closure, law.sj_shear_start) == (
        "jointlab",
        "geometric",
        "mobilised",
    )
    params = law.engine_law().engine_params()
    assert params["sj_geom"] is True and params["sj_mob"] is True
    # Without a shear stiffness there is no shear force to mobilise: unloaded.
    closure_only = SmoothJointConfig(**(LAW | {"sj_ks": "0 GPa/m"}))
    assert closure_only.sj_shear_start == "unloaded"
    assert closure_only.engine_law().engine_params()["sj_mob"] is False


def test_pfc_formulation_is_the_incremental_closure_with_unloaded_contacts():
    law = SmoothJointConfig(**LAW, sj_formulation="pfc")
    assert (law.sj_closure, law.sj_shear_start) == ("incremental", "unloaded")
    params = law.engine_law().engine_params()
    assert params["sj_geom"] is False and params["sj_mob"] is False
    # Each option may still be set on its own, in either formulation.
    mixed = SmoothJointConfig(**LAW, sj_formulation="pfc", sj_closure="geometric")
    assert (mixed.sj_closure, mixed.sj_shear_start) == ("geometric", "unloaded")
    own = SmoothJointConfig(**LAW, sj_shear_start="unloaded")
    assert (own.sj_closure, own.sj_shear_start) == ("geometric", "unloaded")
    # What a run folder's config.toml holds reads back the same.
    assert SmoothJointConfig.model_validate(law.model_dump(mode="json")) == law


def test_an_unknown_formulation_names_the_field():
    with pytest.raises(pydantic.ValidationError, match="sj_formulation") as e:
        SmoothJointConfig(**LAW, sj_formulation="itasca")
    assert e.value.error_count() == 1
