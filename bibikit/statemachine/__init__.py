"""NRP state machines (SMACH, ``.exd`` files) run in bibikit's deterministic loop.

:mod:`~bibikit.statemachine.smach` is a SMACH-compatible core without ROS,
:mod:`~bibikit.statemachine.nrp_states` the NRP's states, :mod:`~bibikit.statemachine.loading`
runs a machine file in globals of its own, and :class:`StateMachines` steps the experiment's
machines once per control period. This package sits beside ``bibikit.tf`` in the import
order: the runtime imports it, it imports messages, seeding and vocabulary only.
"""

from __future__ import annotations

from bibikit.statemachine.nrp_states import MachineContext
from bibikit.statemachine.runner import MachineSource, StateMachines
from bibikit.statemachine.smach import StateMachineError

__all__ = ["MachineContext", "MachineSource", "StateMachineError", "StateMachines"]
