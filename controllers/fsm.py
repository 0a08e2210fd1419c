"""State machines as data: states carry control laws, transitions are predicates.

A `State` names its control law (set points and gains, or a callable the task evaluates). A `Transition`
leaves `source` for `target` when its predicate holds on the observation. The machine records every state
change as an event so the trace and the tests can read the sequence back.
"""
from dataclasses import dataclass, field
from typing import Callable


@dataclass(frozen=True)
class State:
    name: str
    law: object = None


@dataclass(frozen=True)
class Transition:
    source: str
    target: str
    when: Callable
    why: str = ""


@dataclass
class Machine:
    name: str
    states: list
    transitions: list
    initial: str
    current: str = field(init=False)
    names: list = field(init=False)
    index: int = field(init=False)
    changes: list = field(default_factory=list, init=False)

    def __post_init__(self):
        names = [s.name for s in self.states]
        if len(set(names)) != len(names):
            raise ValueError(f"machine {self.name}: duplicate state names {names}")
        for tr in self.transitions:
            if tr.source not in names or tr.target not in names:
                raise ValueError(f"machine {self.name}: transition {tr.source}->{tr.target} names an unknown state")
        if self.initial not in names:
            raise ValueError(f"machine {self.name}: unknown initial state {self.initial}")
        self._by_name = {s.name: s for s in self.states}
        self._out = {n: [tr for tr in self.transitions if tr.source == n] for n in names}
        self.names = names
        self.current = self.initial
        self.index = names.index(self.initial)

    @property
    def state(self):
        return self._by_name[self.current]

    def step(self, obs, t):
        """Take the first transition whose predicate holds; return the new State or None."""
        for tr in self._out[self.current]:
            if tr.when(obs):
                self.force(tr.target, t)
                return self.state
        return None

    def force(self, name, t):
        """Enter state `name` (a user's command, or a transition)."""
        if name not in self._by_name:
            raise ValueError(f"machine {self.name}: unknown state {name}")
        self.changes.append((t, self.current, name))
        self.current = name
        self.index = self.names.index(name)
