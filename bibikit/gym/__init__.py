"""Gymnasium environments from specs (``pip install 'bibikit[gym]'``).

    import gymnasium, bibikit.gym
    env = gymnasium.make("bibikit/Spec-v0", spec="specs/pid_balancer/pid_balancer.yaml")

Importing this package registers ``bibikit/Spec-v0``; ``gymnasium.make("bibikit.gym:
bibikit/Spec-v0", spec=...)`` imports it on the way.
"""

from __future__ import annotations

import gymnasium

from bibikit.gym.env import SpecEnv

ENV_ID = "bibikit/Spec-v0"

if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="bibikit.gym.env:SpecEnv")

__all__ = ["ENV_ID", "SpecEnv"]
