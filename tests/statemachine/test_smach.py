"""The SMACH core: transitions as SMACH defines them, at most one waiting state per control
period, and errors for what SMACH rejects."""

from __future__ import annotations

from typing import Any

import pytest

from bibikit.statemachine import smach
from bibikit.statemachine.smach import Budget, StateMachineError


class Count(smach.State):
    """A waiting state: 'valid' until it has been evaluated ``n`` times."""

    waits = True

    def __init__(self, n: int) -> None:
        super().__init__(outcomes=["valid", "invalid"])
        self.n, self.seen = n, 0

    def execute(self, userdata: Any) -> str:
        self.seen += 1
        return "valid" if self.seen < self.n else "invalid"


def _machine(*states: tuple[str, smach.State, dict], outcomes=("done", "failed")):
    sm = smach.StateMachine(outcomes=list(outcomes))
    with sm:
        for label, state, transitions in states:
            smach.StateMachine.add(label, state, transitions=transitions)
    return sm


def _periods(sm: smach.StateMachine, limit: int = 100) -> tuple[int, str | None, list]:
    moves: list[tuple[str, str, str]] = []
    sm.on_transition = lambda machine, state, outcome, following: moves.append(
        (state, outcome, following))
    sm.start()
    for period in range(1, limit + 1):
        outcome = sm.advance(Budget())
        if outcome is not None:
            return period, outcome, moves
    return limit, None, moves


def test_instant_states_run_back_to_back_and_waiting_ones_once_a_period() -> None:
    calls: list[str] = []

    @smach.cb_interface(outcomes=["next"], output_keys=["note"])
    def first(userdata):
        calls.append("first")
        userdata.note = "written"
        return "next"

    sm = _machine(
        ("FIRST", smach.CBState(first), {"next": "WAIT"}),
        ("WAIT", Count(3), {"valid": "WAIT", "invalid": "LAST"}),
        ("LAST", smach.CBState(lambda ud: calls.append(ud.note) or "ok", outcomes=["ok"]),
         {"ok": "done"}),
    )
    period, outcome, moves = _periods(sm)
    assert (period, outcome) == (3, "done")  # WAIT evaluated in periods 1, 2 and 3
    assert calls == ["first", "written"]
    assert moves == [("FIRST", "next", "WAIT"), ("WAIT", "invalid", "LAST"),
                     ("LAST", "ok", "done")]


def test_an_unmapped_outcome_is_the_machines_outcome_of_that_name() -> None:
    sm = _machine(("A", smach.CBState(lambda ud: "failed", outcomes=["failed"]), {}))
    assert _periods(sm)[:2] == (1, "failed")


def test_machines_nest() -> None:
    inner = _machine(("WAIT", Count(2), {"valid": "WAIT", "invalid": "inner_done"}),
                     outcomes=["inner_done"])
    outer = _machine(("INNER", inner, {"inner_done": "done"}))
    assert _periods(outer)[:2] == (2, "done")


@pytest.mark.parametrize("build, message", [
    (lambda: smach.StateMachine.add("A", smach.CBState(lambda ud: "x", outcomes=["x"])),
     "StateMachine.add('A', ...) outside 'with sm:'"),
    (lambda: _machine(("A", smach.CBState(lambda ud: "x", outcomes=["x"]), {"y": "done"})),
     "state 'A' has no outcome 'y' (its outcomes: x)"),
    (lambda: _machine(("A", smach.CBState(lambda ud: "x", outcomes=["x"]), {}),
                      ("A", smach.CBState(lambda ud: "x", outcomes=["x"]), {})),
     "state label 'A' is used twice"),
    (lambda: _machine(("A", object(), {})), "state 'A' is a object, not a smach.State"),
])
def test_construction_errors(build, message: str) -> None:
    with pytest.raises(StateMachineError) as error:
        build()
    assert error.value.message == message


@pytest.mark.parametrize("states, message", [
    ([("A", smach.CBState(lambda ud: "x", outcomes=["x"]), {"x": "B"})],
     "state 'A' outcome 'x' leads to 'B', which is neither a state nor an outcome"),
    ([("A", smach.CBState(lambda ud: "y", outcomes=["x"]), {"x": "done"})],
     "state 'A' returned outcome 'y', which is not one of its outcomes (x)"),
    ([("A", smach.CBState(lambda ud: 1 / 0, outcomes=["x"]), {"x": "done"})],
     "state 'A' (CBState) failed: ZeroDivisionError: division by zero"),
    ([("A", smach.CBState(lambda ud: "x", outcomes=["x"]), {"x": "A"})],
     "states ran in one control period without a waiting state (at 'A')"),
])
def test_running_errors(states, message: str) -> None:
    with pytest.raises(StateMachineError) as error:
        _periods(_machine(*states))
    assert message in error.value.message
