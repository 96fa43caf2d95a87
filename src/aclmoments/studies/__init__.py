"""Studies over cases and draws: uncertainty bands, error sources, validation metrics, calibration,
the gain study and the benchmark.
"""
