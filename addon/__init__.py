"""The Blender side of Active Motion: settings, panels, rigs, keyframes, and the command line."""
