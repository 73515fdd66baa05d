"""The closed-loop contract of TFHost: order, throttling, triggers, publishing, errors,
resets and seeded randomness."""

from __future__ import annotations

import numpy as np
import pytest

from bibikit.msgs.geometry import Twist
from bibikit.msgs.sensor import Imu
from bibikit.tf import TransferFunctionError
from tests.tf.tf_loop import Loop, host_for

IMU = "/robot/imu"


def _imu(period: int) -> dict:
    return {IMU: Imu(pitch=0.01 * period)}


def test_priority_order_and_phases(parrots):
    host = host_for(parrots)
    code = (
        "@nrp.MapVariable('order', global_key='order', initial_value=[], scope=nrp.GLOBAL)\n"
        "@nrp.Robot2Neuron()\n"
        "def {name}(t, order):\n"
        "    order.value.append('{name}')\n"
    )
    host.load_python(code.format(name="low"), "low.py", priority=1)
    host.load_python(code.format(name="high"), "high.py", priority=5)
    host.load_python(code.replace("Robot2Neuron", "Neuron2Robot").format(name="out"), "out.py",
                     priority=9)
    Loop(host, parrots).run(2)
    assert host.tfs[0].order.value == ["high", "low", "out", "high", "low", "out"]


def test_throttling_rate_and_triggers(parrots):
    host = host_for(parrots)
    host.load_python(
        "@nrp.MapVariable('runs', initial_value=0)\n"
        "@nrp.Robot2Neuron(throttling_rate=10.0)\n"
        "def slow(t, runs):\n"
        "    runs.value += 1\n", "slow.py")
    host.load_python(
        "@nrp.MapRobotSubscriber('imu', Topic('/robot/imu', sensor_msgs.msg.Imu))\n"
        "@nrp.MapVariable('seen', initial_value=None)\n"
        "@nrp.Robot2Neuron(triggers=['imu'])\n"
        "def on_imu(t, imu, seen):\n"
        "    seen.value = (seen.value or []) + [imu.value.pitch]\n", "trig.py")
    loop = Loop(host, parrots)
    loop.run(10, sensors=lambda k: _imu(k) if k in (2, 3, 7) else {})
    assert host.tfs[0].runs.value == 2  # 10 Hz at 50 Hz periods: t = 0 and 0.1 s
    assert host.tfs[1].seen.value == pytest.approx([0.02, 0.03, 0.07])


def test_subscriber_value_changed_and_commands(parrots):
    host = host_for(parrots)
    host.load_python(
        "@nrp.MapRobotSubscriber('imu', Topic('/robot/imu', sensor_msgs.msg.Imu))\n"
        "@nrp.MapRobotSubscriber('cmd', Topic('/robot/cmd_vel', geometry_msgs.msg.Twist))\n"
        "@nrp.MapVariable('log', initial_value=None)\n"
        "@nrp.Neuron2Robot(Topic('/robot/cmd_vel', geometry_msgs.msg.Twist))\n"
        "def drive(t, imu, cmd, log):\n"
        "    log.value = (log.value or []) + [(imu.changed, cmd.value and cmd.value.linear.x)]\n"
        "    if imu.value is None:\n"
        "        return None\n"
        "    return geometry_msgs.msg.Twist(linear=geometry_msgs.msg.Vector3(x=imu.value.pitch))\n",
        "drive.py")
    loop = Loop(host, parrots)
    assert host.commands() == {}
    loop.run(1)
    assert host.commands() == {}  # returned None: nothing published
    loop.run(3, sensors=lambda k: _imu(k) if k != 2 else {})
    assert isinstance(host.commands()["/robot/cmd_vel"], Twist)
    assert host.commands()["/robot/cmd_vel"].linear.x == pytest.approx(0.03)
    # a TF also sees what it published, one period later, as on ROS
    assert host.tfs[0].log.value == [(False, None), (True, None), (False, 0.01), (True, 0.01)]


def test_wrong_return_type_and_exceptions_name_tf_line_and_time(parrots):
    host = host_for(parrots)
    host.load_python(
        "@nrp.Neuron2Robot(Topic('/robot/cmd_vel', geometry_msgs.msg.Twist))\n"
        "def bad(t):\n"
        "    return std_msgs.msg.Float64(1.0)\n", "bad.py")
    with pytest.raises(TransferFunctionError, match=r"'bad' \(bad.py:2\).*Float64.*Twist"):
        Loop(host, parrots).run(1)
    host = host_for(parrots)
    host.load_python(
        "@nrp.Robot2Neuron()\n"
        "def crash(t):\n"
        "    if t > 0.05:\n"
        "        raise RuntimeError('sensor lost')\n", "crash.py", line_offset=10)
    loop = Loop(host, parrots)
    with pytest.raises(TransferFunctionError) as caught:
        loop.run(10)
    error = caught.value
    assert (error.tf_name, error.filename, error.line) == ("crash", "crash.py", 14)
    assert error.time_s == pytest.approx(0.06)
    assert "crash.py:14" in error.message and "t = 0.060 s" in error.message
    assert "RuntimeError: sensor lost" in error.message


def test_on_error_disable_keeps_running_with_an_event(parrots):
    host = host_for(parrots)
    host.load_python(
        "@nrp.MapVariable('runs', initial_value=0)\n"
        "@nrp.Robot2Neuron()\n"
        "def flaky(t, runs):\n"
        "    runs.value += 1\n"
        "    return 1 / (runs.value - 3)\n", "flaky.py", on_error="disable")
    Loop(host, parrots).run(8)
    assert host.tfs[0].runs.value == 3 and host.tfs[0].flawed
    (kind, data), = host.events()
    assert kind == "tf_disabled" and data["tf"] == "flaky" and data["line"] == 5
    assert data["t_s"] == pytest.approx(0.04) and "ZeroDivisionError" in data["error"]
    assert host.events() == []


def test_reset_robot_request_and_nrp_reset(parrots):
    host = host_for(parrots)
    host.load_python(
        "@nrp.MapRobotSubscriber('imu', Topic('/robot/imu', sensor_msgs.msg.Imu))\n"
        "@nrp.MapVariable('falls', initial_value=0)\n"
        "@nrp.MapCSVRecorder('csv', filename='pitch.csv', headers=['t', 'pitch'])\n"
        "@nrp.Robot2Neuron()\n"
        "def watch(t, imu, falls, csv):\n"
        "    if imu.value is not None:\n"
        "        csv.record_entry(round(t, 3), imu.value.pitch)\n"
        "        if abs(imu.value.pitch) > 0.025:\n"
        "            falls.value += 1\n"
        "            nrp.TF_API.reset_robot()\n"
        "            clientLogger.info('fell at', round(t, 2))\n", "watch.py")
    loop = Loop(host, parrots)
    loop.run(3, sensors=_imu)
    assert not host.reset_requested()
    loop.run(1, sensors=_imu)
    assert host.reset_requested() and not host.reset_requested()
    assert host.tfs[0].falls.value == 1
    host.reset()
    tf = host.tfs[0]
    assert tf.falls.value == 0 and tf.imu.value is None and not tf.imu.changed
    loop.run(1, sensors=lambda k: {IMU: Imu(pitch=0.0)})
    assert host.csv_files()["pitch.csv"].splitlines() == [
        "t,pitch,Simulation_reset", "0.0,0.0,", "0.02,0.01,", "0.04,0.02,", "0.06,0.03,",
        "0.08,0.0,RESET"]
    assert host.events() == [("client_log", {"level": "info", "message": "fell at 0.06"})]


def _random_draws(parrots, seed: int, name: str = "dice") -> list[float]:
    host = host_for(parrots, seed=seed)
    host.load_python(
        "import random\n"
        "@nrp.MapVariable('draws', initial_value=None)\n"
        "@nrp.Robot2Neuron()\n"
        f"def {name}(t, draws):\n"
        "    draws.value = (draws.value or []) + [random.random(), np.random.uniform()]\n",
        "dice.py")
    Loop(host, parrots).run(3)
    return host.tfs[0].draws.value


def test_tf_randomness_is_seeded_per_tf(parrots):
    first = _random_draws(parrots, 1)
    assert first == _random_draws(parrots, 1)
    assert first != _random_draws(parrots, 2)
    assert first != _random_draws(parrots, 1, name="other_tf")
    assert len(set(first)) == len(first)


def test_monitor_messages(parrots):
    host = host_for(parrots)
    host.load_python(
        "@nrp.MapSpikeSource('p', nrp.brain.sensors, nrp.poisson, rate=400.0)\n"
        "@nrp.Robot2Neuron()\ndef drive(t, p):\n    pass\n", "d.py")
    host.load_python(
        "@nrp.NeuronMonitor(nrp.brain.sensors, nrp.spike_recorder)\n"
        "def spikes_monitor(t):\n    return True\n"
        "@nrp.NeuronMonitor(nrp.brain.sensors, nrp.population_rate)\n"
        "def rate_monitor(t):\n    return t > 0.03\n", "m.py")
    loop = Loop(host, parrots)
    loop.run(3)
    records = host.monitor_messages()
    topics = [topic for topic, _ in records]
    assert topics == ["/monitor/spike_recorder"] * 3 + ["/monitor/population_rate"]
    spikes = loop.engine.spikes()["sensors"]
    assert records[2][1]["neurons"] == spikes.neuron.tolist()
    assert records[2][1]["times_ms"] == pytest.approx((spikes.step * 0.1).tolist())
    assert records[3][1] == {"monitor": "rate_monitor", "rate": pytest.approx(
        records[3][1]["rate"])} and records[3][1]["rate"] > 0
    assert host.monitor_messages() == []


def test_same_seed_same_input_trains_other_seed_not(parrots):
    def spikes(seed: int) -> np.ndarray:
        host = host_for(parrots, seed=seed)
        host.load_python("@nrp.MapSpikeSource('p', nrp.brain.sensors, nrp.poisson, rate=300.0,"
                         " connector={'mode': 'OneToOne'})\n@nrp.Robot2Neuron()\n"
                         "def drive(t, p):\n    pass\n", "d.py")
        loop = Loop(host, parrots)
        steps: list[int] = []
        loop.run(10, each=lambda _: steps.extend(loop.engine.spikes()["sensors"].step.tolist()))
        return np.asarray(steps)

    assert np.array_equal(spikes(3), spikes(3))
    assert not np.array_equal(spikes(3), spikes(4))


def test_publisher_sends_messages(parrots):
    host = host_for(parrots)
    host.load_python(
        "@nrp.MapRobotPublisher('joint', Topic('/arm/joint_cmd', std_msgs.msg.Float64))\n"
        "@nrp.Neuron2Robot()\n"
        "def move(t, joint):\n"
        "    joint.send_message(std_msgs.msg.Float64(round(10 * t, 3)))\n", "move.py")
    Loop(host, parrots).run(3)
    assert host.commands()["/arm/joint_cmd"].data == pytest.approx(0.4)
