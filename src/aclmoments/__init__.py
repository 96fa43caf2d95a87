"""Knee and ankle joint moments from video-derived pose tracks of ACL-injury situations.

The package holds the numerics of every workflow stage as plain functions on arrays and
tables, so that each stage can be called and tested without Snakemake.
"""

__version__ = "0.1.0"

__all__ = ["run_case"]


def __getattr__(name):
    # run_case on first use: importing the package (as the workflow's planning does) stays
    # free of the numerics.
    # (by name, so that the code fingerprints of the workflow's rules, which parse imports,
    # do not take the whole chain into every rule)
    if name == "run_case":
        import importlib

        return importlib.import_module(f"{__name__}.pipeline.case").run_case
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
