"""The engine's contact laws, one model per law, tagged by the engine's kind name.

Each model holds a law's parameters as the engine takes them (docs/models/<law>.md): SI, angles
in radians, flags as booleans; a parameter left at ``None`` is not passed, so the engine's own
default holds. ``define(world, name)`` defines the law in a world; it is the one place a law's
kind name meets ``World.define_law``. The specimen and joint configs build these from what a
user writes (``MaterialConfig.rock_law``, ``SmoothJointConfig.law``); ``Law`` is the union a
config field can hold, told apart by ``kind``.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from jointlab.config import StrictModel


class EngineLaw(StrictModel):
    """What every law model shares: its parameters for the engine and its definition."""

    def engine_params(self) -> dict[str, float | bool]:
        """The keyword parameters of ``World.define_law`` for this law: the fields as they are
        (the engine takes the same SI units, radians and booleans), less those left unset."""
        return self.model_dump(exclude={"kind"}, exclude_none=True)

    def define(self, world, name: str) -> int:
        """Define this law as ``name`` in ``world``; returns its index."""
        return world.define_law(name, self.kind, **self.engine_params())


class LinearLaw(EngineLaw):
    """Linear springs with Coulomb slip (docs/models/linear.md): ``kn`` (and ``ks``) or the
    deformability method's ``emod`` (and ``kratio``)."""

    kind: Literal["linear"] = "linear"
    kn: float | None = None
    ks: float | None = None
    emod: float | None = None
    kratio: float | None = None
    fric: float | None = None
    dp_nratio: float | None = None
    dp_sratio: float | None = None


class ParallelBondLaw(LinearLaw):
    """The linear parallel bond (docs/models/parallel_bond.md): the linear part's parameters
    (:class:`LinearLaw`'s, which it goes on with once the bond breaks) and a bond (``pb_*``)."""

    kind: Literal["linear_pbond"] = "linear_pbond"  # type: ignore[assignment]
    pb_emod: float | None = None
    pb_kratio: float | None = None
    pb_kn: float | None = None
    pb_ks: float | None = None
    pb_ten: float | None = None
    pb_coh: float | None = None
    pb_fa: float | None = None
    pb_mcf: float | None = None
    pb_rmul: float | None = None


class SmoothJointLaw(EngineLaw):
    """The smooth joint (docs/models/smooth_joint.md): linear ``sj_kn`` or the Barton-Bandis
    closure (``sj_bb_*``), the geometric closure (``sj_geom``) and the mobilised start
    (``sj_mob``) when on, a bond when ``sj_ten`` / ``sj_coh`` are given."""

    kind: Literal["smooth_joint"] = "smooth_joint"
    sj_ks: float | None = None
    sj_fric: float | None = None
    sj_da: float | None = None
    sj_rmul: float | None = None
    sj_kn: float | None = None
    sj_bb_kini: float | None = None
    sj_bb_vm: float | None = None
    sj_bb_kwall: float | None = None
    sj_bb_dmax: float | None = None
    sj_geom: bool = False
    sj_mob: bool = False
    sj_ten: float | None = None
    sj_coh: float | None = None
    sj_fa: float | None = None


Law = Annotated[LinearLaw | ParallelBondLaw | SmoothJointLaw, Field(discriminator="kind")]
