"""The Brazilian test's stop (docs/lab.md): a stress drop ends the test only once a crack lies
in the middle of the loaded diameter, so a crush under a flat platen does not end it."""

import tomllib
from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError
from specimens import copy

from jointlab.lab.platen.analysis import PostPeakStop
from jointlab.lab.platen.brazilian import BrazilianConfig, SplitStop, squeeze, summarize
from jointlab.specimen import build_specimen

EXAMPLE = Path(__file__).parents[2] / "examples" / "gypsum_brazilian.toml"


class Cracks:
    """A stand-in world whose cracks lie at the given heights."""

    def __init__(self, y):
        self.y = np.asarray(y, dtype=float)

    def cracks(self):
        return {"y": self.y}


def split_stop(y):
    # A 10 mm disc centred at y = 5 mm; the middle half of the loaded diameter is 2.5-7.5 mm.
    return SplitStop(PostPeakStop(0.7, 0.05, 5e-4), Cracks(y), 5e-3, 0.5 * 5e-3)


def test_a_drop_with_cracks_under_the_platens_only_goes_on():
    # Cracks 0.2 mm from the top and bottom of the disc (0.96 R from the centre): a crush.
    assert split_stop([9.8e-3, 0.2e-3]).reason(2e-3, 0.6, 1.0) is None


def test_a_drop_with_a_crack_in_the_middle_stops():
    # One crack at 7.4 mm, inside the band (0.48 R from the centre).
    assert split_stop([9.8e-3, 7.4e-3]).reason(2e-3, 0.6, 1.0) == "stress fell to 0.7 of the peak"
    # No drop (0.8 of the peak), no stop, whatever the cracks.
    assert split_stop([5e-3]).reason(2e-3, 0.8, 1.0) is None


def test_the_strain_limit_stops_without_a_split():
    assert split_stop([]).reason(0.05, 0.6, 1.0) == "strain limit 0.05 reached"


def test_split_zone_out_of_range_names_the_field():
    cfg = tomllib.loads(EXAMPLE.read_text())
    with pytest.raises(ValidationError, match="split_zone"):
        BrazilianConfig(**{**cfg, "stop": {"split_zone": 1.5}})


@pytest.fixture(scope="module")
def gypsum():
    """The soft gypsum joint study's gypsum disc of the example (1109 discs, ~20 s), with the
    default stop."""
    cfg = tomllib.loads(EXAMPLE.read_text())
    cfg.pop("stop", None)
    cfg["threads"] = 2
    c = BrazilianConfig(**cfg)
    return c, build_specimen(c.specimen, c.material, threads=c.threads)


@pytest.mark.validation
def test_gypsum_disc_is_not_stopped_by_the_platen_crush(gypsum):
    # Measured: the discs under the bottom platen crush at 0.221 MPa (10 cracks by the bottom of
    # the dip, all 0.87-0.97 R from the centre) and the stress falls to 0.46 of that before it
    # rises to the split, 0.410 MPa, along the loaded diameter. The old rule (any drop to 0.7)
    # stops at the crush, the default goes on to the split: 0.3 MPa lies about halfway between
    # the two peaks, so either side is told apart with margin.
    cfg, spec = gypsum
    old = cfg.model_copy(update={"stop": cfg.stop.model_copy(update={"require_split": False})})
    s_old = copy(spec)
    crush = summarize(old, s_old, squeeze(old, s_old, progress=False))
    s_new = copy(spec)
    split = summarize(cfg, s_new, squeeze(cfg, s_new, progress=False))
    assert crush["tensile_strength_pa"] < 0.3e6 < split["tensile_strength_pa"]
    assert crush["stop_reason"] == split["stop_reason"] == "stress fell to 0.7 of the peak"
    y = s_new.world.cracks()["y"]
    assert np.any(np.abs(y - 5e-3) <= 0.5 * 5e-3)
