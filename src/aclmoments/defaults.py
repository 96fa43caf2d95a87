"""The configured defaults: the config schema's (``workflow/schemas/config.schema.yaml``), the
one source of every default of a configured setting. A function that falls back to a
configured value when its caller gives none reads it here, never from a literal of its own."""

from __future__ import annotations

import copy
from functools import cache
from pathlib import Path

from .formats.yamlfile import read_yaml


def schema_dir() -> Path:
    """``workflow/schemas`` of the repository the package is installed from (editable, from
    ``src/``, as the README installs it)."""
    return Path(__file__).resolve().parents[2] / "workflow" / "schemas"


def _defaults(node: dict):
    value = copy.deepcopy(node.get("default"))
    props = node.get("properties")
    if props:
        nested = {k: _defaults(p) for k, p in props.items() if "default" in p or "properties" in p}
        value = {**(value or {}), **nested}
    return value


@cache
def _schema_defaults() -> dict:
    schema = read_yaml(schema_dir() / "config.schema.yaml")
    return _defaults(schema)


def schema_defaults() -> dict:
    """The configuration that the config schema's defaults alone make (a copy): what a
    config that sets no key runs with, and what config/config.yaml sets (a test keeps the
    two equal). The one source of every configured default."""
    return copy.deepcopy(_schema_defaults())


def configured(*path: str):
    """The configured default of one key (the schema's; a copy), e.g.
    ``configured("simulation", "timestep_s")``: what a function takes when its caller gives
    no value for a configured setting."""
    node = _schema_defaults()
    for key in path:
        node = node[key]
    return copy.deepcopy(node)
