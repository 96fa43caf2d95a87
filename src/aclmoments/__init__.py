"""Knee and ankle joint moments from video-derived pose tracks of ACL-injury situations.

The package holds the numerics of every workflow stage as plain functions on arrays and
tables, so that each stage can be called and tested without Snakemake.
"""

__version__ = "0.1.0"
