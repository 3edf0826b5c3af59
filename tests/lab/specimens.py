"""Bonded specimens shared by the lab tests: the validation tier's 20 x 40 mm (~740 discs) and
the fast tier's 12 x 24 mm (~270 discs). Each is built once per test session."""

import dataclasses
import json

import pytest

from jointlab.engine import World
from jointlab.specimen import MaterialConfig, PackingConfig, Specimen, build_specimen

# ~740 discs, 25 across: small enough for seconds per test, large enough for a stable modulus.
PACKING = dict(
    width=0.02,
    height=0.04,
    r_min=0.0004,
    r_max=0.00066,
    isotropic_stress=1e5,
    seed=1,
    porosity=0.165,
    porosity_tolerance=0.02,
)
# The lab tests are not about packing: a wide porosity tolerance lets the same packing
# settings serve every material below (jamming porosity moves by ~0.01 between them).
# E = 1 GPa keeps the time step long (fast tests); strengths of a weak rock.
MATERIAL = dict(emod=1e9, pb_emod=1e9, pb_ten=4e6, pb_coh=4e6, pb_fa=30)
# The same discs in a specimen of 267 discs (15 across) for the fast tier: the tests that run on
# both say what each gives.
SIZES = {"small": dict(width=0.012, height=0.024), "base": {}}


def sizes() -> list:
    """pytest params over the specimen size: "small" in the fast tier, "base" (PACKING's own)
    in the validation tier."""
    return [pytest.param("small"), pytest.param("base", marks=pytest.mark.validation)]


def packing(**kw) -> PackingConfig:
    return PackingConfig(**{**PACKING, **kw})


def material(**kw) -> MaterialConfig:
    return MaterialConfig(**{**MATERIAL, **kw})


# Genesis is deterministic (the same configs give the same specimen bit for bit, see
# tests/specimen), so a specimen built once serves every test that asks for the same one.
_BUILT: dict[str, Specimen] = {}


def build(packing_kw=None, material_kw=None) -> Specimen:
    """The specimen of these settings, as a fresh copy the caller may load and break."""
    key = json.dumps([packing_kw or {}, material_kw or {}], sort_keys=True)
    if key not in _BUILT:
        _BUILT[key] = build_specimen(packing(**(packing_kw or {})), material(**(material_kw or {})))
    return copy(_BUILT[key])


def copy(spec: Specimen) -> Specimen:
    """An independent specimen with the same state (the world goes through its checkpoint
    format, which restores it bit for bit)."""
    return dataclasses.replace(
        spec, world=World.from_bytes(spec.world.to_bytes()), walls=dict(spec.walls)
    )
