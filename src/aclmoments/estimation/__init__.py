"""Estimates from the pose: smoothing and differentiation, contact phases, the ground reaction force
and centre of pressure, and the measured force's stance.
"""
