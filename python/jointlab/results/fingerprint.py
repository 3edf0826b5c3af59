"""What a run folder records so that a resumed run is still the run it started as.

provenance.json keeps the resolved config the run started with (``config``), its hash
(``config_sha256``) and the engine's format (``engine_format``: the compiled engine's checkpoint
format and the package version, with their hash ``engine_format_sha256``). A resume compares
them with the folder's config.toml and the engine running now and refuses on any difference,
naming what changed: a checkpoint made under 5 MPa must not continue as a 2 MPa run.

The hash is SHA-256 of the record as compact JSON with sorted keys, so that the way a value was
written (``"5 MPa"`` or ``5e6``, comments, key order) does not matter, only its resolved value.
Fields that cannot change the results (``threads``: 1 and 2 threads give the same bits) are
left out of the comparison, so a run may be resumed on a machine with other cores.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from jointlab.results.files import ResultsError, drop_none, to_plain

#: Config fields that do not change the results and so may change on resume.
RESULT_NEUTRAL = ("threads",)
#: How many changed fields a refusal lists before it says "and N more".
LISTED_CHANGES = 3


class ResumeRefused(ResultsError):
    """The run folder's config or the engine differs from what the run started with."""


def config_record(config: Any) -> dict[str, Any]:
    """The resolved config as config.toml holds it: plain values, SI, None left out."""
    if hasattr(config, "model_dump"):
        data = config.model_dump(mode="json")
    elif isinstance(config, Mapping):
        data = dict(config)
    else:
        raise ResultsError(f"config must be a pydantic model or a dict, not {type(config)}")
    return drop_none(to_plain(data))


def digest(data: Any) -> str:
    """SHA-256 of ``data`` as compact JSON with sorted keys."""
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _compared(record: Mapping[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in record.items() if k not in RESULT_NEUTRAL}


def config_sha256(record: Mapping[str, Any]) -> str:
    return digest(_compared(record))


def engine_format() -> dict[str, Any]:
    """The versions a checkpoint depends on: the engine's checkpoint format and the package."""
    import jointlab

    fmt: dict[str, Any] = {"jointlab_version": jointlab.__version__}
    try:
        from jointlab import engine

        fmt["checkpoint_format_version"] = engine.CHECKPOINT_FORMAT_VERSION
    except ImportError:  # no compiled engine: nothing can be resumed, nothing to compare
        fmt["checkpoint_format_version"] = None
    return fmt


def fingerprint(record: Mapping[str, Any]) -> dict[str, Any]:
    """The provenance.json keys that a resume checks."""
    fmt = engine_format()
    return {
        "config": dict(record),
        "config_sha256": config_sha256(record),
        "engine_format": fmt,
        "engine_format_sha256": digest(fmt),
    }


_ABSENT = object()


def _show(value: Any) -> str:
    return "(absent)" if value is _ABSENT else json.dumps(value)


def differences(old: Any, new: Any, prefix: str = "") -> list[str]:
    """``field.path: old -> new`` for every leaf that differs between two records."""
    if isinstance(old, Mapping) and isinstance(new, Mapping):
        out = []
        for key in sorted(set(old) | set(new), key=str):
            path = f"{prefix}.{key}" if prefix else str(key)
            out += differences(old.get(key, _ABSENT), new.get(key, _ABSENT), path)
        return out
    if old == new and type(old) is type(new):
        return []
    if isinstance(old, int | float) and isinstance(new, int | float) and old == new:
        return []  # 5000000 and 5000000.0 are the same stress
    return [f"{prefix or 'config'}: {_show(old)} -> {_show(new)}"]


def check_unchanged(root: Path, provenance: Mapping[str, Any], record: Mapping[str, Any]) -> None:
    """Raise :class:`ResumeRefused` unless ``record`` (the config now) and the engine now are
    those the run in ``root`` started with (``provenance``, its provenance.json)."""
    root = Path(root)
    if "config_sha256" not in provenance or "engine_format" not in provenance:
        raise ResumeRefused(
            f"cannot continue {root}: its provenance.json records no config_sha256 (a run folder"
            " of an older jointlab), so nothing can tell whether config.toml changed; start it"
            " again with --overwrite"
        )
    fmt = engine_format()
    changed = differences(provenance["engine_format"], fmt)
    if changed:
        raise ResumeRefused(
            f"cannot continue {root}: its checkpoint was written by another engine"
            f" ({'; '.join(changed)}); finish it with that version, or start it again with"
            " --overwrite"
        )
    if provenance["config_sha256"] == config_sha256(record):
        return
    changed = differences(_compared(provenance.get("config", {})), _compared(record))
    listed = "; ".join(changed[:LISTED_CHANGES]) or "config_sha256 differs"
    if len(changed) > LISTED_CHANGES:
        listed += f"; and {len(changed) - LISTED_CHANGES} more"
    raise ResumeRefused(
        f"cannot continue {root}: its config differs from the one the run started with"
        f" ({listed}); undo the change to continue it, or start it again with --overwrite"
    )
