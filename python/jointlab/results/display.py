"""How the report shows numbers: summary keys grouped by meaning with their display units, and
a config in the units a config is written in (MPa, mm, degrees) instead of its stored SI.

summary.json stays SI (keys end in their unit: ``_pa``, ``_m``, ``_m_per_s``, ``_fraction``);
only the report converts, from the key's suffix (:data:`SUFFIX_UNITS`), or for a config field
from the quantity kind its type declares (:data:`KIND_UNITS`).
"""

from __future__ import annotations

import enum
import fnmatch
import math
import typing
from collections.abc import Mapping, Sequence
from typing import Any

from pydantic import BaseModel

from jointlab.results.files import to_plain

# Key suffix -> (display unit, SI value per display unit); the first matching suffix wins, so
# the longer ones come first (``_m_per_s`` before ``_s``, ``_pa_per_m`` before ``_m``).
SUFFIX_UNITS = (
    ("_pa_per_m", "GPa/m", 1e9),
    ("_m_per_s", "mm/s", 1e-3),
    ("_n_per_m", "kN/m", 1e3),
    ("_j_per_m", "J/m", 1.0),
    ("_per_s", "1/s", 1.0),
    ("_pa", "MPa", 1e6),
    ("_m", "mm", 1e-3),
    ("_deg", "deg", 1.0),
    ("_rad", "deg", math.pi / 180.0),
    ("_seconds", "s", 1.0),
    ("_s", "s", 1.0),
    ("_fraction", "%", 0.01),
    ("_percent", "%", 1.0),
)
# Dimensionless keys that are fractions although their name does not say so.
FRACTION_KEYS = frozenset({"porosity"})


def summary_unit(key: str) -> tuple[str, float]:
    """Display unit and factor (SI value / factor = shown value) of a summary key; ("", 1) for
    counts and ratios."""
    for suffix, unit, factor in SUFFIX_UNITS:
        if key.endswith(suffix):
            return unit, factor
    if key in FRACTION_KEYS:
        return "%", 0.01
    return "", 1.0


def quantity_name(key: str) -> str:
    """The key without its unit suffix, in words: ``peak_shear_stress_pa`` -> "peak shear
    stress"."""
    for suffix, _, _ in SUFFIX_UNITS:
        if key.endswith(suffix):
            if suffix not in _WORD_SUFFIXES:
                key = key[: -len(suffix)]
            break
    return key.replace("_", " ")


# Suffixes that are words of the name as well as units: "wall seconds", "broken bond fraction".
_WORD_SUFFIXES = frozenset({"_seconds", "_fraction", "_percent"})


# Summary groups in the report's order: (title, key patterns). A key goes into the first group
# with a matching pattern; keys no group names are shown last, under "Other".
GROUPS: tuple[tuple[str, tuple[str, ...]], ...] = (
    (
        "Strength",
        (
            "peak_*stress_pa",
            "shear_displacement_at_peak_m",
            "normal_stress_at_peak_pa",
            "peak_at_end",
            "residual_shear_stress_pa",
            "residual_*stress_pa",
            "ucs_pa",
            "tensile_strength_pa",
            "*_strength_pa",
            "axial_strain_at_peak",
        ),
    ),
    (
        "Against the criteria (difference = (measured - criterion) / criterion)",
        (
            "barton_peak_shear_stress_pa",
            "barton_difference_percent",
            "barton_*",
            "patton_peak_shear_stress_pa",
            "patton_difference_percent",
            "patton_*",
            "basic_friction_*",
            "residual_difference_percent",
            "mohr_coulomb_*",
        ),
    ),
    (
        "Deformation",
        ("*dilation*", "*modulus*", "poisson_ratio", "*normal_displacement*", "*closure_m"),
    ),
    (
        "Loading",
        (
            "test",
            "boundary_condition",
            "normal_stress_set_pa",
            "k_cns_pa_per_m",
            "normal_stress_max_error_fraction",
            "*velocity*",
            "*strain_rate*",
            "inertial_number*",
            "shear_displacement_m",
            "stop_reason",
            "confining_*",
            "target_*",
            "max_*",
        ),
    ),
    ("Criteria inputs", ("jrc", "jcs_pa", "phi_b_deg", "asperity_angle_deg")),
    ("Joint", ("joint_*",)),
    ("Bonds and cracks", ("bonds*", "cracks_*", "broken_bond_fraction")),
    ("Specimen", ("particles", "porosity*", "specimen_*", "upper_*", "lower_*")),
    ("Run", ("steps", "*_steps", "*seconds", "engine_fraction", "runs", "succeeded", "failed")),
)


def format_value(value: Any) -> str:
    """A value as the report shows it (4 significant digits, thousands separated)."""
    if value is None:
        return "n/a"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return f"{value:,}"
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, list):
        return ", ".join(format_value(v) for v in value)
    if isinstance(value, Mapping):
        return "; ".join(f"{k}: {format_value(v)}" for k, v in value.items()) or "none"
    return str(value)


def summary_row(key: str, value: Any) -> dict[str, str]:
    """One row of the summary table: name, value in its display unit, the unit, the key and
    its SI value as summary.json holds it."""
    value = to_plain(value)
    unit, factor = summary_unit(key)

    def shown(v: Any) -> Any:
        if isinstance(v, list):
            return [shown(x) for x in v]
        numeric = isinstance(v, int | float) and not isinstance(v, bool)
        return v / factor if numeric and factor != 1 else v

    si = repr(value) if isinstance(value, float) else format_value(value)
    return {
        "key": key,
        "name": quantity_name(key),
        "value": format_value(shown(value)),
        "unit": unit,
        "si": si,
    }


def summary_groups(
    summary: Mapping[str, Any], groups: Sequence[tuple[str, Sequence[str]]] = GROUPS
) -> list[dict[str, Any]]:
    """The summary as ``[{"title": ..., "rows": [...]}, ...]`` in the order of ``groups``
    (keys in the order of the group's patterns), then "Other"; empty groups are left out."""
    left = list(summary)
    out = []
    for title, patterns in (*groups, ("Other", ("*",))):
        keys = []
        for pattern in patterns:
            keys += [k for k in left if fnmatch.fnmatchcase(k, pattern) and k not in keys]
        left = [k for k in left if k not in keys]
        if keys:
            out.append({"title": title, "rows": [summary_row(k, summary[k]) for k in keys]})
    return out


# Config quantity kind (jointlab.units) -> (display unit, SI value per display unit). The units
# are ones the config reader accepts, so the shown config can be pasted back into a file.
KIND_UNITS = {
    "length": ("mm", 1e-3),
    "stress": ("MPa", 1e6),
    "angle": ("deg", math.pi / 180.0),
    "velocity": ("mm/s", 1e-3),
    "stiffness_per_area": ("GPa/m", 1e9),
    "stiffness": ("MN/m", 1e6),
    "force": ("kN", 1e3),
    "time": ("s", 1.0),
    "density": ("kg/m3", 1.0),
    "rate": ("1/s", 1.0),
}


def _quantity_kind(annotation: Any, metadata: Sequence[Any] = ()) -> str | None:
    """The jointlab.units kind a field's type declares (through Optional and list), if any."""
    for m in metadata:
        kind = getattr(m, "kind", None)
        if isinstance(kind, str) and kind in KIND_UNITS:
            return kind
    if typing.get_origin(annotation) is typing.Annotated:
        base, *extra = typing.get_args(annotation)
        return _quantity_kind(None, extra) or _quantity_kind(base)
    for arg in typing.get_args(annotation):
        kind = _quantity_kind(arg)
        if kind is not None:
            return kind
    return None


def _quantity(value: float, kind: str) -> str:
    unit, factor = KIND_UNITS[kind]
    return f"{value / factor:.12g} {unit}"


def config_in_units(model: BaseModel) -> dict[str, Any]:
    """A config model as a dict for TOML, each quantity as the string a config file would give
    it ("1 MPa", "30 deg", "0.6 mm"); other values as config.toml holds them. Fields at None
    are left out (TOML has no null)."""
    out: dict[str, Any] = {}
    for name, field in type(model).model_fields.items():
        value = getattr(model, name)
        kind = _quantity_kind(field.annotation, field.metadata)
        shown = _value_in_units(value, kind)
        if shown is not None:
            out[name] = shown
    return out


def _value_in_units(value: Any, kind: str | None) -> Any:
    if value is None:
        return None
    if isinstance(value, BaseModel):
        return config_in_units(value)
    if isinstance(value, list | tuple):
        return [v for v in (_value_in_units(x, kind) for x in value) if v is not None]
    if kind is not None and isinstance(value, int | float) and not isinstance(value, bool):
        return _quantity(float(value), kind)
    if isinstance(value, enum.Enum):
        value = value.value
    return to_plain(value)
