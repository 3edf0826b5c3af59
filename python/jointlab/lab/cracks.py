"""The bond and crack counts every lab test reports, under one definition.

``bonds`` are the bonds a test can break: those installed in the specimen less those a joint
cut through it (a cut is not a crack). Each one that breaks is a crack in the engine's crack
log, from the first break on (during genesis, seating or consolidation included), so at any
moment ``bonds = intact + cracks_tension + cracks_shear`` and
``broken_bond_fraction = (cracks_tension + cracks_shear) / bonds``.
"""

from __future__ import annotations

from typing import Any


def crack_summary(world: Any) -> dict[str, float]:
    """``bonds``, ``cracks_tension``, ``cracks_shear`` and ``broken_bond_fraction`` (0 to 1)
    of an engine world, as history rows and summary.json carry them."""
    tension, shear = world.crack_counts()
    intact = world.bond_counts()[0]
    bonds = intact + tension + shear
    return {
        "bonds": bonds,
        "cracks_tension": tension,
        "cracks_shear": shear,
        "broken_bond_fraction": (tension + shear) / bonds if bonds else 0.0,
    }
