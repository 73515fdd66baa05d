"""What the loop writes to the recording every period: robot, command and brain topics.

Topic names and schemas are the recording contract of design.md: ``/robot/imu``,
``/robot/cmd_vel``, ``/robot/pose``, ``/brain/<population>/spikes``, and, where the spec asks,
``/brain/<population>/voltage`` and ``/brain/<projection>/weights``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from bibikit.brain.engine import Engine
from bibikit.msgs.geometry import Twist
from bibikit.msgs.sensor import Imu
from bibikit.record import Recorder
from bibikit.record import schemas as s
from bibikit.record.templates import MessageTemplate, encode_pose_in_frame, encode_spikes
from bibikit.runtime.plan import RunPlan

IMU_TOPIC = "/robot/imu"
CMD_VEL_TOPIC = "/robot/cmd_vel"
POSE_TOPIC = "/robot/pose"
_IMU = MessageTemplate(Imu)
_TWIST = MessageTemplate(Twist)


class TopicRecorder:
    """Registers the run's topics and writes one period of them at a time."""

    def __init__(self, recorder: Recorder, plan: RunPlan, resolution_ms: float) -> None:
        self._recorder = recorder
        self._resolution_ms = resolution_ms
        self._populations = tuple(plan.populations)
        self._voltages = plan.recording.voltages
        self._weights = plan.recording.weights
        self._every = plan.recording.every
        self._period = 0
        self._spike_topics = [(name, f"/brain/{name}/spikes") for name in self._populations]
        if plan.world is not None:
            recorder.register(IMU_TOPIC, *s.IMU)
            recorder.register(CMD_VEL_TOPIC, *s.TWIST)
            recorder.register(POSE_TOPIC, *s.POSE_IN_FRAME)
        for name in self._populations:
            recorder.register(f"/brain/{name}/spikes", *s.SPIKES)
        for name in self._voltages:
            recorder.register(f"/brain/{name}/voltage", *s.VOLTAGE)
        for name in self._weights:
            recorder.register(f"/brain/{name}/weights", *s.WEIGHTS)

    def period(
        self,
        now_ns: int,
        engine: Engine,
        sensors: Mapping[str, Any],
        commands: Mapping[str, Any],
        world: Any,
    ) -> None:
        """Write the period that ended at ``now_ns``."""
        write = self._recorder.write
        if world is not None:
            for message in sensors.values():
                if isinstance(message, Imu):
                    write(IMU_TOPIC, now_ns, _IMU.encode(message))
                    break
            for message in commands.values():
                if isinstance(message, Twist):
                    write(CMD_VEL_TOPIC, now_ns, _TWIST.encode(message))
                    break
            position, orientation = world.base_pose()
            write(POSE_TOPIC, now_ns, encode_pose_in_frame(now_ns, position, orientation))
        spikes = engine.spikes()
        for name, topic in self._spike_topics:
            batch = spikes[name]
            write(topic, now_ns, encode_spikes(batch.neuron, batch.step, self._resolution_ms))
        self._period += 1
        if self._period % self._every:
            return
        for name in self._voltages:
            write(f"/brain/{name}/voltage", now_ns, {"V_m": engine.voltages(name).tolist()})
        for name in self._weights:
            write(f"/brain/{name}/weights", now_ns, {"weight": engine.weights(name).tolist()})
