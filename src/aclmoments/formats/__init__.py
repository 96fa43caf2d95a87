"""File formats in and out: pose files (BVH, CSV, OpenSim), force plates, the workflow's Parquet
tables and the OpenSim and BVH exports.
"""
