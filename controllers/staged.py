"""Runs made before the bake's own: a scenario chosen by simulating first (the juggler's rehearsal).

A task may make its scenario by a generator (`scenario_steps(settings)`) that yields the runs it wants
made first, each with `advance(events)`, `done`, `fraction` and a `label`, and returns the Scenario once
it has seen them. `drive` runs such a generator straight through; `Staged` runs it in steps, with the
Runner's interface, so a modal operator shows the rehearsal's progress and Esc stops it like the bake.
Either way the runs, and so the scenario chosen, are the same: what a run does never depends on how
its events are split into steps. A run may offer to record as the bake records (`record_as`, which
`Staged` calls before it starts) and to be the bake of the scenario returned (`as_bake`): then `Staged`
keeps it instead of simulating the same clip again.
"""
from .sim import Runner

STEP_EVENTS = 200   # events of a run before the bake's between two progress reports (Staged.run)


def drive(steps):
    """The Scenario the generator `steps` returns, each run it yields made to its end first."""
    try:
        while True:
            steps.send(None).advance()
    except StopIteration as stop:
        return stop.value


class Staged:
    """The Runner's interface (advance, done, fraction, result, run, scn) over the runs `steps` yields and
    then the Runner of the scenario it returns. `stage` names what runs now ("simulating" for the bake's
    own run) and `stage_fraction` how far it is."""

    def __init__(self, steps, trace_rate=200.0, frame_times=()):
        self._steps, self._runner_args = steps, (trace_rate, frame_times)
        self.main = self.scn = self.current = None
        self._next()

    def _next(self):
        """On to the next run: the generator's next, recorded as the bake records where it can be, or the
        bake's own once it returns the scenario: the last run, where that run is the bake (as_bake), else
        a new Runner."""
        try:
            self.current = self._steps.send(None)
        except StopIteration as stop:
            kept = getattr(self.current, "as_bake", None)
            self.main = (kept(stop.value) if kept else None) or Runner(stop.value, *self._runner_args)
            self.scn, self.current = self.main.scn, self.main
            return
        record = getattr(self.current, "record_as", None)
        if record:
            record(*self._runner_args)

    @property
    def done(self):
        return self.main is not None and self.main.done

    @property
    def fraction(self):
        """Of the run going now: each run before the bake's covers the clip, and may be the bake."""
        return self.current.fraction

    @property
    def stage(self):
        return "simulating" if self.main is not None else self.current.label

    @property
    def stage_fraction(self):
        return self.current.fraction

    def advance(self, events=None):
        """Run up to `events` more events of the run now going (all of every run when None); a run before
        the bake's that ends gives way to the next, which starts at the next call."""
        while self.main is None:
            self.current.advance(events)
            if not self.current.done:
                return self.fraction
            self._next()
            if events is not None:
                return self.fraction
        return self.main.advance(events)

    def run(self, progress=None, every=0.02):
        """Run to the end, calling `progress(fraction)` every `every` of the bake's run, and before it
        `progress(fraction, stage)` with the run now going and how far it is."""
        while self.main is None:
            if progress:
                progress(self.stage_fraction, self.stage)
            self.advance(STEP_EVENTS)
        if progress and self.main.done:   # the last run before it was the bake
            progress(1.0)
        return self.main.run(progress, every)

    def result(self):
        return self.main.result()
