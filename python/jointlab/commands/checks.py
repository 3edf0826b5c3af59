"""What every run command checks before it makes a run folder, and the folder a refused run
must not leave behind.

A run command (``jointlab shear``, ``ucs``, ``closure`` ...) validates its config, applies
``--threads``, estimates the disc count (refused above :data:`MAX_DISCS` unless ``--force``)
and places the joint's profile in the specimen, all before the run folder exists: a mistake
found there leaves nothing on disk. A run that fails later, before its first checkpoint, takes
the folder it made with it (:func:`no_partial_folder`), so the same command, re-run after the
fix, needs no ``--overwrite``.
"""

from __future__ import annotations

import errno
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import typer

from jointlab.errors import JointlabError

# The largest specimen a command builds without --force. A time step costs about linearly in
# the disc count, ~2.4 million disc-steps a second on one thread (a 120-disc UCS runs ~20,000
# steps/s), and a test takes a few hundred thousand steps besides its genesis: minutes at the
# demo's ~4,200 discs, most of a day at 200,000, weeks at millions. The full-size set-ups the
# examples/ files name need 30,000 at most.
MAX_DISCS = 200_000

FORCE_HELP = f"build a specimen estimated above {MAX_DISCS:,} discs (refused without it)"


def with_threads(cfg, threads: int | None):
    """The config with ``--threads`` in place of its own, checked as the config's field is."""
    if threads is None:
        return cfg
    from pydantic import ValidationError

    out = cfg.model_copy()
    try:
        # Validates the one field (ge=1, le=256) and the model's own checks, as loading does.
        type(cfg).__pydantic_validator__.validate_assignment(out, "threads", threads)
    except ValidationError as e:
        msg = e.errors()[0]["msg"]
        raise JointlabError(f"--threads: {msg}, got {threads}") from None
    return out


def estimated_discs(cfg) -> int:
    """Discs the config's specimen will hold, from its area, porosity and radius ranges (shear
    box genesis: each block's own range, split at the joint's level)."""
    from jointlab.specimen.packing import estimated_discs as from_packing

    packing = cfg.specimen
    joint = getattr(cfg, "joint", None)
    if (
        joint is None
        or joint.method != "shear_box"
        or (joint.upper is None and joint.lower is None)
    ):
        return from_packing(packing)
    from jointlab.specimen.joints import block_ranges

    width, height = packing.size
    level = 0.5 * height if joint.level is None else float(joint.level)
    ranges = block_ranges(packing, joint.lower, joint.upper)
    areas = {"lower": width * level, "upper": width * (height - level)}
    return from_packing(packing, {k: (areas[k], lo, hi) for k, (_, lo, hi) in ranges.items()})


def check_size(cfg, force: bool) -> int:
    """The disc estimate; a JointlabError above MAX_DISCS unless ``force`` (then a warning
    line with the estimate)."""
    n = estimated_discs(cfg)
    if n > MAX_DISCS:
        what = (
            f"the specimen needs about {n:,} discs ({cfg.specimen.width * 1e3:.4g} x "
            f"{cfg.specimen.height * 1e3:.4g} mm at radii {cfg.specimen.r_min * 1e3:.3g}-"
            f"{cfg.specimen.r_max * 1e3:.3g} mm)"
            if cfg.specimen.shape == "rectangle"
            else f"the specimen needs about {n:,} discs"
        )
        if not force:
            raise JointlabError(
                f"specimen: {what}, above the limit of {MAX_DISCS:,}: larger radii or a smaller "
                "specimen, or --force to build it anyway"
            )
        typer.echo(f"note: {what}, above {MAX_DISCS:,} (--force)", err=True)
    return n


def preflight(cfg, *, force: bool, base_dir: Path | None) -> None:
    """Every check a run can make before genesis: the disc count, the joint's profile read and
    placed in the specimen (a JointError when it does not fit), a shear box's gap."""
    check_size(cfg, force)
    joint = getattr(cfg, "joint", None)
    if joint is not None:
        from jointlab.specimen.jointed import joint_geometry

        poly, _ = joint_geometry(cfg.specimen, joint, base_dir)
        box = getattr(cfg, "box", None)
        if box is not None and box.gap is not None:  # the default is a disc diameter
            from jointlab.lab.shear.box import check_gap

            check_gap(poly, cfg.specimen.height, box.gap)


# What a run folder holds before the run has produced anything: a folder with only these
# (and temp files of atomic writes) holds no result, so removing it loses nothing.
_BEFORE_ANY_RESULT = {"config.toml", "provenance.json"}


@contextmanager
def no_partial_folder(out: Path) -> Iterator[None]:
    """Remove ``out`` if this command made it (it did not exist before) and fails before the
    run wrote anything but its config and provenance: a refused run leaves no folder that a
    re-run would have to ``--overwrite``. A folder with a checkpoint, a history or any other
    result is kept (``jointlab resume`` continues a shear run from its checkpoint); a folder
    that existed before is never touched here."""
    out = Path(out)
    existed = out.exists()
    try:
        yield
    except BaseException as e:
        if isinstance(e, OSError) and e.filename is None:
            # A write that failed mid-file (a full disk) names no path; the run folder's is it.
            e.filename = str(out)
        if not existed and out.is_dir() and _holds_no_result(out):
            shutil.rmtree(out, ignore_errors=True)
        if _full(e) and (out / "checkpoint").is_dir():  # results.store.CHECKPOINT_DIR
            raise JointlabError(
                f"cannot write {e.filename}: {e.strerror}; the run's last checkpoint is kept: "
                f"free some space, then jointlab resume {out}"
            ) from e
        raise


def _full(e: BaseException) -> bool:
    return isinstance(e, OSError) and e.errno in (errno.ENOSPC, errno.EDQUOT)


def _holds_no_result(folder: Path) -> bool:
    return all(p.name in _BEFORE_ANY_RESULT or p.name.startswith(".") for p in folder.iterdir())
