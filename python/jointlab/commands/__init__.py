"""Command families of the ``jointlab`` CLI. Each module exposes ``register(app)``."""

from __future__ import annotations

import importlib

import typer

# One module per family; add a name here when a family lands.
FAMILIES: list[str] = ["profile", "lab", "shear", "schema", "validate"]


def register_all(app: typer.Typer) -> None:
    for name in FAMILIES:
        importlib.import_module(f"jointlab.commands.{name}").register(app)
