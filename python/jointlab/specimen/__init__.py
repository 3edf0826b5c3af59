"""Specimen builders: bonded-particle rock packings for the lab tests.

``build_specimen(PackingConfig(...), MaterialConfig(...))`` returns a :class:`Specimen` whose
``world`` is bonded, with its walls in place. See docs/specimen.md.
"""

from jointlab.specimen.config import MaterialConfig, PackingConfig, Region
from jointlab.specimen.genesis import Specimen, build_specimen

__all__ = ["MaterialConfig", "PackingConfig", "Region", "Specimen", "build_specimen"]
