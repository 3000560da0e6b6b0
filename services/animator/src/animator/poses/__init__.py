"""Poses at keys (§6.3): wrist targets in gesture space, arm and leg IK, palm orientation, gaze."""
