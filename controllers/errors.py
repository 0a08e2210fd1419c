"""The two failures the outside world sees: bad input (exit 2) and a simulation that failed (exit 3)."""


class InputError(ValueError):
    """A setting was wrong. The message names the option, the value given and what is allowed."""

    def __init__(self, option, value, allowed):
        self.option, self.value, self.allowed = option, value, allowed
        super().__init__(f"{option}: got {value!r}; {allowed}")


class SimulationError(RuntimeError):
    """The simulation diverged, raised a MuJoCo warning, or produced a non-finite state."""
