"""Thin operators: read the scene's settings, run the core, hand the result to the Blender side."""
