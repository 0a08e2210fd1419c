"""`python -m active_motion VERB ...`: the command line (bpy is imported only by the verbs that need it)."""
import sys

from .addon.cli import main

sys.exit(main())
