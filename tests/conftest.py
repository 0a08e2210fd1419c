import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run_cli(*args, cwd=None, timeout=600):
    """`python -m active_motion ARGS`, as a user types it; returns the CompletedProcess."""
    return subprocess.run([sys.executable, "-m", "active_motion", *map(str, args)], cwd=cwd or ROOT,
                          capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="session")
def swing_40s():
    """The figure 5 run: pump 20 s, coast 10 s, pump 10 s from 10 degrees (simulated once per session)."""
    from active_motion.controllers.sim import simulate
    from active_motion.controllers.tasks import swing

    return simulate(swing.scenario(swing.Settings()))
