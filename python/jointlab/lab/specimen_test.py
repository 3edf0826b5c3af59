"""The base of every lab test's config: the specimen it builds, its rock and the engine threads.

UCS, Brazilian, direct tension, biaxial, joint closure and direct shear derive from
:class:`SpecimenTest` and add their own sections. The field order is the one a config error is
reported in (the first failing field) and a written config.toml lists its values in.
"""

from __future__ import annotations

from pydantic import Field

from jointlab.config import StrictModel
from jointlab.specimen.config import MaterialConfig, PackingConfig


class SpecimenTest(StrictModel):
    """A test on one generated specimen. The same config gives the same specimen and results
    bit for bit, whatever ``threads`` is."""

    threads: int = Field(default=1, ge=1, le=256)
    specimen: PackingConfig
    material: MaterialConfig
