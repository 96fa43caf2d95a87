"""The body model and its mechanics: anthropometry, the MJCF model in both engines, COM kinematics,
sole points, loads, inverse dynamics and the tracking simulation.
"""
