"""`jointlab schema TEST`: the JSON schema of a test's config, for editors that complete and
check TOML files (e.g. Even Better TOML's `#:schema` directive or a `[[schema]]` rule)."""

from __future__ import annotations

import importlib
import json
from pathlib import Path
from typing import Annotated

import typer

from jointlab.commands.lab import TESTS
from jointlab.errors import JointlabError

# test: (module, config class); the platen and closure tests are the lab commands' own table.
CONFIGS = {"shear": ("jointlab.lab.shear.config", "ShearConfig")} | {
    name: (module, cls) for name, (module, cls, _, _) in TESTS.items()
}


def config_schema(test: str) -> dict:
    """The JSON schema (draft 2020-12, validation mode) of ``test``'s config model."""
    if test not in CONFIGS:
        raise JointlabError(f"schema: unknown test {test!r}; one of {', '.join(CONFIGS)}")
    module, cls = CONFIGS[test]
    model = getattr(importlib.import_module(module), cls)
    schema = model.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = f"jointlab {test} config"
    return schema


def schema(
    test: Annotated[str, typer.Argument(help=f"the test: {', '.join(CONFIGS)}")],
    out: Annotated[
        Path | None, typer.Option("--out", help="file to write (default: standard output)")
    ] = None,
) -> None:
    """Print the JSON schema of TEST's config file: every field, its unit and its default.

    For editors that complete and check TOML configs (README.md, "Command line")."""
    text = json.dumps(config_schema(test), indent=2, ensure_ascii=False) + "\n"
    if out is None:
        typer.echo(text, nl=False)
    else:
        try:
            out.write_text(text, encoding="utf-8")
        except OSError as e:
            raise JointlabError(f"--out: cannot write {out}: {e.strerror}") from None
        typer.echo(f"schema: {out}")


def register(app: typer.Typer) -> None:
    app.command("schema")(schema)
