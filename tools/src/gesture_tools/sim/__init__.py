"""Tooling of the animator's MuJoCo simulation, run by hand, never by the service.

tuning   §6.6's gain sampling procedure; its output ships as `animator/data/gains/<id>.json`
report   the motion quality of a simulated clip against its kinematic counterpart
"""
