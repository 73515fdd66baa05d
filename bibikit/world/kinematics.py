"""Differential-drive kinematics: a body twist to two wheel speeds."""

from __future__ import annotations


def wheel_speeds(
    linear_x: float, angular_z: float, wheel_radius: float, wheel_separation: float
) -> tuple[float, float]:
    """Left and right wheel angular velocities (rad/s) for a body twist.

    ω_left = (v − ω_z·L/2)/r and ω_right = (v + ω_z·L/2)/r, with the left wheel on +y, so a
    positive ``angular_z`` turns the robot to the left (counter-clockwise seen from above).

    Args:
        linear_x: forward speed v (m/s).
        angular_z: yaw rate ω_z (rad/s).
        wheel_radius: r (m).
        wheel_separation: track L (m).
    """
    half_track = angular_z * wheel_separation / 2.0
    return (linear_x - half_track) / wheel_radius, (linear_x + half_track) / wheel_radius
