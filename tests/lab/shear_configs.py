"""Direct shear set-ups shared by the shear tests: a 30 x 20 mm box of ~560 discs (BASE), and
the fast tier's 20 x 12 mm box of ~220 discs (SMALL)."""

import copy

import pytest

from jointlab.lab.shear.config import ShearConfig

BASE = {
    "threads": 1,
    "specimen": dict(
        width="30 mm",
        height="20 mm",
        r_min="0.4 mm",
        r_max="0.66 mm",
        porosity=0.165,
        porosity_tolerance=0.02,
        isotropic_stress="0.1 MPa",
        seed=3,
    ),
    "material": dict(emod="1 GPa", pb_emod="1 GPa", pb_ten="4 MPa", pb_coh="4 MPa", pb_fa=30),
    "joint": {
        "method": "cut",
        "law": dict(sj_kn="20 GPa/m", sj_ks="8 GPa/m", sj_fric=0.5),
    },
    "normal": {"stress": "1 MPa"},
    "shearing": {"displacement": "0.6 mm", "sample_every": 200, "circles": 3},
}


# The fast tier's box: the same discs and rock in 20 x 12 mm, 223 discs at seed 3. Its planar
# joint has ~15 contacts across (37 in BASE), so each contact that forms or parts moves the
# joint's forces by more: its numbers are measured apart from BASE's (the tests say which).
SMALL = {"width": "20 mm", "height": "12 mm"}


BOXES = {"small": SMALL, "base": {}}


def boxes() -> list:
    """pytest params over the box: "small" in the fast tier, "base" (BASE's own 30 x 20 mm) in
    the validation tier; ``config(specimen=BOXES[name])`` builds it."""
    return [pytest.param("small"), pytest.param("base", marks=pytest.mark.validation)]


def config(**sections) -> ShearConfig:
    """BASE with each given section updated (a dict merges into the section)."""
    data = copy.deepcopy(BASE)
    for key, value in sections.items():
        if isinstance(value, dict) and isinstance(data.get(key), dict):
            data[key] = {**data[key], **value}
        else:
            data[key] = value
    return ShearConfig.model_validate(data)


# The improved shear box genesis study's planar mortar joint at 7 MPa (20% of the mortar's
# UCS, its Fig. 2): Table 1's rock (E 5.2 GPa, kn/ks 1.4, friction 0.6, bonds 21.8 MPa) with
# discs twice its size (0.5-0.6 mm, ~560 discs: the test must stay short) and the improved
# joint: Table 4's Barton-Bandis closure with its maximum closure, in the geometric closure mode.
MORTAR = {
    "emod": "5.2 GPa",
    "kratio": 1.4,
    "fric": 0.6,
    "pb_emod": "5.2 GPa",
    "pb_kratio": 1.4,
    "pb_ten": "21.8 MPa",
    "pb_coh": "21.8 MPa",
    "pb_fa": 0,
}
IMPROVED_SJ = {
    "sj_bb_kini": "6 GPa/m",
    "sj_bb_vm": "0.397 mm",
    "sj_bb_kwall": "100 GPa/m",
    "sj_bb_dmax": "0.3 mm",
    "sj_ks": "4.5 GPa/m",
    "sj_fric": 0.7,
    "sj_closure": "geometric",
}
MU_SIGMA = 0.7 * 7e6
MEAN_DIAMETER = 1.1e-3


def mortar_config(
    law: dict | None = None, *, checking: bool = True, stress: float = 7e6
) -> ShearConfig:
    """The planar mortar joint above (shear box genesis, the upper block moving) sheared by ten
    mean diameters at I = 1e-4, which keeps a run near a minute; ``law`` updates
    IMPROVED_SJ."""
    return config(
        threads=2,
        specimen={
            "width": "40 mm",
            "height": "16 mm",
            "r_min": "0.5 mm",
            "r_max": "0.6 mm",
            # 1% of the mortar's UCS (the improved shear box genesis study, step 3)
            "isotropic_stress": "0.34 MPa",
        },
        material=MORTAR,
        joint={
            "method": "shear_box",
            "side_checking": checking,
            "law": {**IMPROVED_SJ, **(law or {})},
        },
        box={"moving": "upper"},
        normal={"stress": stress},
        shearing={"displacement": 10 * MEAN_DIAMETER, "inertial_number": 1e-4, "circles": 0},
    )
