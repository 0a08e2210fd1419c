"""Active Motion: physically simulated characters baked into keyframed actions.

The extension root. Blender loads it as ``bl_ext.<repo>.active_motion``; the command line loads it as
``active_motion``. Nothing Blender-side is imported until ``register()`` runs.
"""


def register():
    from .addon import registration

    registration.register()


def unregister():
    from .addon import registration

    registration.unregister()
