"""Reading TOML configs into pydantic models, with errors a user can act on.

Every lab test has one pydantic model; a TOML file maps onto it one to one. Quantities accept
SI numbers or strings with units (see :mod:`jointlab.units`). Every config model derives from
:class:`StrictModel`: unknown keys are errors, so a typo never silently falls back to a default.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import TypeVar

from pydantic import BaseModel, ConfigDict, ValidationError

from jointlab.errors import JointlabError

M = TypeVar("M", bound=BaseModel)


class StrictModel(BaseModel):
    """The base of every config model: a key the model does not know is an error, and so is a
    float field given ``inf`` or ``nan`` (TOML writes both; no physical parameter is either, and
    a non-finite value would run and then vanish from the resolved config.toml, which has no
    way to write it)."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


class FrozenModel(StrictModel):
    """A strict model that cannot be changed once validated: the specimen and joint configs,
    which a built specimen keeps as the record of what it was built from."""

    model_config = ConfigDict(frozen=True)


class ConfigError(JointlabError):
    """A config file that cannot be read or does not validate; the message names the file
    and the field."""


def read_toml(path: str | Path) -> dict:
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"config file {path} not found")
    try:
        with path.open("rb") as f:
            return tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{path}: not valid TOML: {e}") from None
    except UnicodeDecodeError as e:  # TOML is UTF-8; an editor saved it in another encoding
        raise ConfigError(
            f"{path}: not valid TOML: byte {e.start} is not UTF-8 (save the file as UTF-8)"
        ) from None
    except OSError as e:  # a config the user may not read, a folder named like a file
        raise ConfigError(f"cannot read config file {path}: {e.strerror}") from None


def validate(data: dict, model: type[M], source: str = "config") -> M:
    """Validate a dict against a model; the first error names the field path and the value."""
    try:
        return model.model_validate(data)
    except ValidationError as e:
        err = e.errors()[0]
        # A model's own check (no location) names its fields in its message.
        loc = f"{'.'.join(str(p) for p in err['loc'])}: " if err["loc"] else ""
        more = f" (and {e.error_count() - 1} more)" if e.error_count() > 1 else ""
        msg = err["msg"].removeprefix("Value error, ")
        raise ConfigError(f"{source}: {loc}{msg}{more}") from None


def load_config(path: str | Path, model: type[M]) -> M:
    """Read and validate a TOML config file."""
    return validate(read_toml(path), model, source=str(path))
