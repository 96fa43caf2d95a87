"""YAML documents of the package and the workflow (configuration, schemas, designs), parsed
with libyaml's C parser where PyYAML has it: the same documents as ``yaml.safe_load`` (same
resolver and constructors), about ten times faster to parse, which the workflow's planning
pays on every Snakemake invocation."""

from __future__ import annotations

from pathlib import Path

import yaml

#: PyYAML's safe loader, the C one when libyaml is available.
SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def load_yaml(text: str):
    """``yaml.safe_load(text)``, with the C parser when available."""
    return yaml.load(text, Loader=SAFE_LOADER)


def read_yaml(path: str | Path):
    """:func:`load_yaml` of a file's text."""
    return load_yaml(Path(path).read_text())
