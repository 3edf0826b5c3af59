"""Physical quantities given as SI floats or as strings with units ("1 MPa", "0.5 mm/min").

jointlab works in SI internally (m, kg, s, N, Pa). Users write what they have on the lab sheet;
this module turns it into SI. A small table is enough for the quantities rock mechanics uses, so
there is no dependency on a full units library.

Angles are the exception to "a bare number is SI": a bare number is read as degrees, because
that is how every friction and asperity angle is quoted. ``"0.5 rad"`` is accepted too.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Annotated, Any

from pydantic import BeforeValidator, GetJsonSchemaHandler, PlainSerializer
from pydantic_core import CoreSchema

from jointlab.errors import JointlabError

# Each dimension maps unit spellings to their factor to SI. Spellings are matched exactly after
# removing spaces, so "MPa" and "mpa" are different (milli- vs mega- must not be guessed).
_LENGTH = {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6, "µm": 1e-6, "km": 1e3}
_STRESS = {
    "Pa": 1.0,
    "kPa": 1e3,
    "MPa": 1e6,
    "GPa": 1e9,
    "N/m2": 1.0,
    "N/m^2": 1.0,
    "N/mm2": 1e6,
    "N/mm^2": 1e6,
}
_TIME = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "min": 60.0, "h": 3600.0}
_FORCE = {"N": 1.0, "kN": 1e3, "MN": 1e6}

UNITS: dict[str, dict[str, float]] = {
    "length": _LENGTH,
    "stress": _STRESS,
    "force": _FORCE,
    "time": _TIME,
    "angle": {"deg": math.pi / 180.0, "°": math.pi / 180.0, "rad": 1.0},
    "velocity": {f"{lu}/{tu}": lf / tf for lu, lf in _LENGTH.items() for tu, tf in _TIME.items()},
    # Joint stiffness: stress per unit closure.
    "stiffness_per_area": {
        f"{su}/{lu}": sf / lf for su, sf in _STRESS.items() for lu, lf in _LENGTH.items()
    },
    # Contact stiffness: force per unit overlap (2D discs carry t = 1 m, so N/m).
    "stiffness": {f"{fu}/{lu}": ff / lf for fu, ff in _FORCE.items() for lu, lf in _LENGTH.items()},
    "density": {"kg/m3": 1.0, "kg/m^3": 1.0, "g/cm3": 1e3, "g/cm^3": 1e3, "t/m3": 1e3},
    "rate": {"1/s": 1.0, "/s": 1.0, "1/min": 1 / 60.0, "/min": 1 / 60.0},
    "dimensionless": {"": 1.0, "%": 0.01},
}

_NUMBER = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


class UnitError(JointlabError):
    """A quantity string that cannot be read as the expected kind of quantity."""


def parse_quantity(value: float | int | str, kind: str) -> float:
    """Return ``value`` in SI units (angles in radians).

    ``kind`` is one of the keys of :data:`UNITS`. A bare number is already SI, except an angle,
    which is degrees. Raises :class:`UnitError` naming the value and the accepted units.
    """
    if kind not in UNITS:
        raise KeyError(f"unknown quantity kind {kind!r}; known: {', '.join(sorted(UNITS))}")
    table = UNITS[kind]
    if isinstance(value, bool):
        raise UnitError(f"{value!r} is not {_a(kind)}")
    if isinstance(value, int | float):
        number, unit = float(value), None
    elif isinstance(value, str):
        m = _NUMBER.match(value)
        if m is None:
            raise UnitError(
                f"cannot read {value!r} as {_a(kind)}: expected a number and a unit, "
                f"e.g. '1.5 {_example(kind)}'"
            )
        number, unit = float(m.group(1)), m.group(2).replace(" ", "")
    else:
        raise UnitError(
            f"{value!r} is not {_a(kind)}: give a number or a string like '1.5 {_example(kind)}'"
        )
    if unit is None or unit == "":
        factor = table["deg"] if kind == "angle" else 1.0
    elif unit in table:
        factor = table[unit]
    else:
        raise UnitError(
            f"unknown unit {unit!r} for {_a(kind)} in {value!r}; "
            f"accepted: {', '.join(_sample_units(table))}"
        )
    result = number * factor
    if not math.isfinite(result):
        raise UnitError(f"{value!r} is not a finite {kind}")
    return result


def parse_list(value: str | float | list, kind: str) -> list[float]:
    """Read a comma-separated list where a trailing unit applies to every bare entry.

    ``"0.4,1,2MPa"`` gives ``[4e5, 1e6, 2e6]``; entries with their own unit keep it.
    """
    if isinstance(value, list | tuple):
        return [parse_quantity(v, kind) for v in value]
    if not isinstance(value, str):
        return [parse_quantity(value, kind)]
    parts = [p.strip() for p in value.split(",") if p.strip()]
    if not parts:
        raise UnitError(f"empty list of {kind} values")
    last = _NUMBER.match(parts[-1])
    shared_unit = last.group(2) if last else ""
    out = []
    for p in parts:
        m = _NUMBER.match(p)
        if m is not None and m.group(2) == "" and shared_unit:
            p = f"{m.group(1)} {shared_unit}"
        out.append(parse_quantity(p, kind))
    return out


def _a(kind: str) -> str:
    return f"an {kind}" if kind[0] in "aeiou" else f"a {kind}"


def _example(kind: str) -> str:
    return next((u for u in UNITS[kind] if u), "")


def _sample_units(table: dict[str, float]) -> list[str]:
    units = [u for u in table if u]
    return units if len(units) <= 12 else units[:12] + ["..."]


def _validator(kind: str) -> BeforeValidator:
    return BeforeValidator(lambda v: parse_quantity(v, kind))


# What a bare number means for each kind (angles are degrees; the rest SI), and an example of
# each as a lab sheet writes it.
BARE_UNIT = {
    "length": ("m", "0.5 mm"),
    "stress": ("Pa", "1 MPa"),
    "force": ("N", "10 kN"),
    "time": ("s", "10 min"),
    "angle": ("deg", "30 deg"),
    "velocity": ("m/s", "0.5 mm/min"),
    "stiffness_per_area": ("Pa/m", "1 GPa/m"),
    "stiffness": ("N/m", "1 MN/m"),
    "density": ("kg/m3", "2650 kg/m3"),
    "rate": ("1/s", "0.01 1/s"),
}


@dataclass(frozen=True)
class _QuantitySchema:
    """The JSON schema of a quantity field: the number (with the field's bounds, in BARE_UNIT)
    or a string with a unit, so that an editor checking a TOML file against the schema accepts
    "1 MPa" as the config does."""

    kind: str

    def __get_pydantic_json_schema__(
        self, core_schema: CoreSchema, handler: GetJsonSchemaHandler
    ) -> dict[str, Any]:
        number = handler(core_schema)
        if self.kind == "angle":
            # The field's bounds hold for the stored radians; a bare number is read in degrees.
            for key in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
                if key in number:
                    number[key] = math.degrees(number[key])
        text = {
            "type": "string",
            "pattern": r"^\s*[-+0-9.eE]+\s*\S*\s*$",
            "examples": [BARE_UNIT[self.kind][1]],
        }
        return {
            "anyOf": [number, text],
            "description": f"a number in {BARE_UNIT[self.kind][0]} or a string with a unit "
            f"({', '.join(_sample_units(UNITS[self.kind]))})",
        }


def _quantity(kind: str) -> Any:
    if kind == "angle":
        # A bare number reads as degrees, so an angle is written back (config.toml) with its
        # unit: read again it is the same radians, bit for bit, and a resume sees the same run.
        rad = PlainSerializer(lambda v: f"{v!r} rad", return_type=str, when_used="json")
        return Annotated[float, _validator(kind), _QuantitySchema(kind), rad]
    return Annotated[float, _validator(kind), _QuantitySchema(kind)]


# Pydantic field types: a config field typed ``Stress`` accepts 1e6 or "1 MPa" and stores 1e6.
Length = _quantity("length")
Stress = _quantity("stress")
Force = _quantity("force")
Time = _quantity("time")
Angle = _quantity("angle")
Velocity = _quantity("velocity")
StiffnessPerArea = _quantity("stiffness_per_area")
Stiffness = _quantity("stiffness")
Density = _quantity("density")
Rate = _quantity("rate")
