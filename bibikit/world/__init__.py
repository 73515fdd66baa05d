"""The body half of an experiment: a headless, deterministic pybullet world.

``World`` (in ``bibikit.world.world``) builds terrain and robot from a ``WorldPlan``
(``bibikit.world.plan``), steps physics, reads sensors, applies actuator commands and reports
events. ``bibikit.world.baseline`` is the classical PD balancer, free of pybullet.
"""
