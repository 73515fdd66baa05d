"""The Foxglove layout shipped as ``docs/foxglove_layout.json``: the robot in the 3D view
(the recorded ``/scene`` moved by ``/tf``), pitch and the speed command over time, and a
spike raster (each period's spiking neuron indices as points), built with foxglove-sdk's
own layout classes so the file is in the format Foxglove reads.

    python -m bibikit.record.foxglove_layout > docs/foxglove_layout.json
"""

from __future__ import annotations

import json

import foxglove.layouts as fl

from bibikit.msgs.scene import WORLD_FRAME
from bibikit.vocabulary import (
    CMD_VEL_TOPIC,
    IMU_TOPIC,
    SCENE_TOPIC,
    TF_TOPIC,
    spikes_topic,
)

RASTER_POPULATIONS = ("pitch", "pitch_rate", "speed", "motor", "dopamine")
"""The populations of the shipped self-balancing experiment, drawn in the raster."""


def layout_json(base_link: str = "chassis",
                populations: tuple[str, ...] = RASTER_POPULATIONS) -> str:
    """The layout as indented JSON text.

    Args:
        base_link: the link the 3D view follows.
        populations: the populations of the spike raster.
    """
    three_d = fl.ThreeDeePanel(title="robot", config=fl.ThreeDeeConfig(
        follow_tf=base_link, fixed_frame=WORLD_FRAME,
        topics={SCENE_TOPIC: fl.BaseRendererSceneUpdateTopicSettings(visible=True)}))
    pitch = fl.PlotPanel(title="pitch (rad) and speed command (m/s)", config=fl.PlotConfig(
        paths=[fl.PlotSeries(value=f"{IMU_TOPIC}.pitch", label="pitch"),
               fl.PlotSeries(value=f"{CMD_VEL_TOPIC}.linear.x", label="command")]))
    raster = fl.PlotPanel(title="spikes (neuron index per period)", config=fl.PlotConfig(
        paths=[fl.PlotSeries(value=f"{spikes_topic(name)}.neurons[:]", label=name,
                             show_line=False) for name in populations]))
    layout = fl.Layout(content=fl.SplitContainer(direction="row", items=[
        fl.SplitItem(proportion=3, content=three_d),
        fl.SplitItem(proportion=2, content=fl.SplitContainer(direction="column", items=[
            fl.SplitItem(proportion=1, content=pitch),
            fl.SplitItem(proportion=1, content=raster)]))]))
    return json.dumps(json.loads(layout.to_json()), indent=2) + "\n"


TOPICS = (SCENE_TOPIC, TF_TOPIC, IMU_TOPIC, CMD_VEL_TOPIC)
"""Topics the layout reads besides the spikes (``/tf`` through the 3D view's frames)."""

if __name__ == "__main__":
    print(layout_json(), end="")
