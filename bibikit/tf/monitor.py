"""NeuronMonitor readings as recordable messages (the NRP published them on ROS topics
``/monitor/<type>``; bibikit hands them to the recording)."""

from __future__ import annotations

from typing import Any

import numpy as np

from bibikit.tf.sinks import LeakyIntegratorAlpha, LeakyIntegratorExp, PopulationRate, Sink

SCHEMAS: dict[str, tuple[str, dict[str, Any]]] = {
    "/monitor/spike_recorder": ("bibikit.SpikeEvent", {
        "type": "object", "properties": {
            "monitor": {"type": "string"},
            "neurons": {"type": "array", "items": {"type": "integer"}},
            "times_ms": {"type": "array", "items": {"type": "number"}}}}),
    "/monitor/leaky_integrator_alpha": ("bibikit.MonitorVoltage", {
        "type": "object", "properties": {"monitor": {"type": "string"},
                                         "voltage": {"type": "number", "description": "mV"}}}),
    "/monitor/leaky_integrator_exp": ("bibikit.MonitorVoltage", {
        "type": "object", "properties": {"monitor": {"type": "string"},
                                         "voltage": {"type": "number", "description": "mV"}}}),
    "/monitor/population_rate": ("bibikit.SpikeRate", {
        "type": "object", "properties": {"monitor": {"type": "string"},
                                         "rate": {"type": "number", "description": "Hz"}}}),
}


def monitor_payload(name: str, device: Sink) -> tuple[str, dict[str, Any]]:
    """(topic, payload) of monitor ``name`` reading ``device`` now."""
    if isinstance(device, (LeakyIntegratorAlpha, LeakyIntegratorExp)):
        return f"/monitor/{device.type_name}", {"monitor": name,
                                                "voltage": float(np.sum(device.voltage))}
    if isinstance(device, PopulationRate):
        return "/monitor/population_rate", {"monitor": name, "rate": float(np.sum(device.rate))}
    times = device.times
    rows = np.concatenate(times) if isinstance(times, list) else times
    return "/monitor/spike_recorder", {"monitor": name,
                                       "neurons": rows[:, 0].astype(np.int64).tolist(),
                                       "times_ms": rows[:, 1].tolist()}
