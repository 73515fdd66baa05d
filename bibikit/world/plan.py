"""The frozen world plan: everything the pybullet world needs, filled from the spec.

The runtime builds one :class:`WorldPlan` from the validated spec and hands it to
:class:`bibikit.world.world.World`. Units are SI (m, s, rad, N, N·m) except ``physics_step_ms``;
times inside the world are integer nanoseconds (``bibikit.simtime``). Each node may carry a
``where`` ("spec.yaml:22:5") that the world quotes when something defined there goes wrong.
A sensor's or actuator's ``robot_id`` names the robot carrying it (``""``: the first robot,
``WorldPlan.robot``; an experiment with several bodies has the others in ``robots``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from bibikit.vocabulary import (
    BASE_POSE_TOPIC,
    CAMERA_TOPIC,
    CMD_VEL_TOPIC,
    IMU_TOPIC,
    JOINT_STATES_TOPIC,
    LASER_TOPIC,
    MODEL_STATES_TOPIC,
    ODOMETRY_TOPIC,
)

Vector = tuple[float, float, float]


@dataclass(frozen=True)
class ArenaPlan:
    """Four walls enclosing the terrain, centred on the origin.

    Args:
        half_extent: distance from the origin to each wall's inner face (m).
        height: wall height (m).
        thickness: wall thickness (m).
    """

    half_extent: float = 2.0
    height: float = 0.3
    thickness: float = 0.05


@dataclass(frozen=True)
class PosePlan:
    """A spawn pose, as the NRP's ``robotPose``: the model frame in the world (m, rad)."""

    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    roll: float = 0.0
    pitch: float = 0.0
    yaw: float = 0.0


@dataclass(frozen=True)
class RobotPlan:
    """The robot model and where it starts.

    Args:
        model: path of a URDF (``.urdf``), SDF (``.sdf``) or MJCF (``.xml``, ``.mjcf``) file.
        base_link: the link whose pose the pose sensor reports and falls are judged by;
            ``""`` means the model's root link.
        pose: spawn pose of the model's root link (its link frame, not its centre of mass).
        robot_id: the robot's NRP id (its name in model states and to state machines).
        fixed_base: weld the root link to the world at the spawn pose (a URDF model).
    """

    model: Path
    base_link: str = ""
    pose: PosePlan = field(default_factory=PosePlan)
    robot_id: str = "robot"
    where: str = ""
    fixed_base: bool = False


@dataclass(frozen=True)
class ImuNoise:
    """Standard deviations of zero-mean Gaussian noise added to each IMU reading.

    Args:
        orientation: on roll, pitch and yaw (rad); the quaternion is rebuilt from them.
        angular_velocity: on each body-frame rate (rad/s).
        linear_acceleration: on each body-frame acceleration (m/s²).
    """

    orientation: float = 0.0
    angular_velocity: float = 0.0
    linear_acceleration: float = 0.0


@dataclass(frozen=True)
class ImuPlan:
    """An IMU fixed to ``link``: orientation, body-frame rates, specific force (gravity in)."""

    name: str = "imu"
    link: str = "chassis"
    topic: str = IMU_TOPIC
    noise: ImuNoise = field(default_factory=ImuNoise)
    where: str = ""
    robot_id: str = ""


@dataclass(frozen=True)
class JointStatesPlan:
    """Positions (rad), velocities (rad/s) and applied motor efforts (N·m) of ``joints``."""

    topic: str = JOINT_STATES_TOPIC
    joints: tuple[str, ...] = ()
    where: str = ""
    robot_id: str = ""


@dataclass(frozen=True)
class BasePosePlan:
    """The base link's pose in the world (its link frame; m and a quaternion)."""

    topic: str = BASE_POSE_TOPIC
    where: str = ""
    robot_id: str = ""


@dataclass(frozen=True)
class LinkSensorPlan:
    """A sensor fixed to ``link`` at ``xyz`` (m) / ``rpy`` (rad) in the link frame, reading at
    ``rate`` (readings per second of simulated time; ``bibikit.world.rate``): what a camera and
    a laser have alike."""

    name: str = ""
    link: str = "chassis"
    topic: str = ""
    rate: float = 10.0
    xyz: Vector = (0.0, 0.0, 0.0)
    rpy: Vector = (0.0, 0.0, 0.0)
    where: str = ""
    robot_id: str = ""


@dataclass(frozen=True)
class CameraPlan(LinkSensorPlan):
    """A camera rendered by pybullet's TinyRenderer at ``rate`` (frames per second of
    simulated time), looking along +x of its frame.

    Args:
        horizontal_fov: horizontal field of view (rad); the vertical one follows from the
            aspect ratio.
        near, far: clipping distances (m).
        sees_own_robot: render the robot carrying the camera too.
    """

    name: str = "camera"
    topic: str = CAMERA_TOPIC
    width: int = 160
    height: int = 120
    horizontal_fov: float = 1.0472
    near: float = 0.05
    far: float = 50.0
    sees_own_robot: bool = False


@dataclass(frozen=True)
class LaserPlan(LinkSensorPlan):
    """A planar laser scanner, scanning at ``rate`` (scans per second of simulated time).

    Args:
        samples: beams per scan, evenly spaced from ``min_angle`` to ``max_angle`` (rad, both
            included; counter-clockwise about the scanner's z axis, 0 along its +x).
        range_min, range_max: the ranges it reads (m); a beam starts ``range_min`` from the
            scanner, and one that hits nothing reads +inf.
        noise: standard deviation of zero-mean Gaussian noise on each range (m), drawn from
            the seeded stream ``world.laser.<name>``.
        aliases: more topics the same scans are published on (not recorded again).
    """

    name: str = "laser"
    topic: str = LASER_TOPIC
    samples: int = 360
    min_angle: float = -1.5707963267948966
    max_angle: float = 1.5707963267948966
    range_min: float = 0.1
    range_max: float = 10.0
    noise: float = 0.0
    aliases: tuple[str, ...] = ()


@dataclass(frozen=True)
class OdometryPlan:
    """The base link's pose in the world and its velocity in its own frame
    (nav_msgs/Odometry, the pose in ``frame_id``)."""

    topic: str = ODOMETRY_TOPIC
    frame_id: str = "odom"
    where: str = ""
    robot_id: str = ""


@dataclass(frozen=True)
class DiffDrivePlan:
    """Differential drive: a Twist (``linear.x`` m/s, ``angular.z`` rad/s) becomes two wheel
    velocity targets driven by velocity motors limited to ``max_torque``.

    Args:
        left_joint: joint of the left (+y) wheel; + velocity rolls the robot forward (+x).
        right_joint: joint of the right (−y) wheel.
        wheel_radius: r (m).
        wheel_separation: track L between the wheels' contact points (m).
        max_torque: torque limit of each wheel motor (N·m).
        max_wheel_speed: optional clip of each wheel's velocity target (rad/s).
        max_acceleration: optional limit on each wheel's rim acceleration (m/s²): the
            targets ramp to a new command, substep by substep.
        left_followers, right_followers: more wheels on each side, driven at that side's
            speed (a skid-steer robot such as the Husky).
    """

    left_joint: str
    right_joint: str
    wheel_radius: float
    wheel_separation: float
    max_torque: float
    topic: str = CMD_VEL_TOPIC
    max_wheel_speed: float | None = None
    max_acceleration: float | None = None
    left_followers: tuple[str, ...] = ()
    right_followers: tuple[str, ...] = ()
    where: str = ""
    robot_id: str = ""


@dataclass(frozen=True)
class JointMotorPlan:
    """Velocity (rad/s), torque (N·m) or position (rad) commands for ``joints``.

    Commands arrive as ``std_msgs.Float64`` (one joint) or ``sensor_msgs.JointState`` (named
    joints; its ``velocity``, ``effort`` or ``position`` field).

    Args:
        mode: ``"velocity"`` (velocity motor limited to ``max_torque``), ``"torque"`` (the
            command is the torque, clipped to ``±max_torque``) or ``"position"`` (the command
            is a target angle, reached with at most ``max_torque`` and ``max_velocity``).
        max_velocity: speed limit of a position motor (rad/s).
    """

    topic: str
    joints: tuple[str, ...]
    mode: Literal["velocity", "torque", "position"]
    max_torque: float
    where: str = ""
    max_velocity: float | None = None
    initial: tuple[float, ...] = ()
    """Position mode: each joint's target from the start and after a reset, where the joint
    is placed (rad) [0 each]."""
    robot_id: str = ""


@dataclass(frozen=True)
class JointPairPlan:
    """Two joints (a, b) of one robot whose mean (a + b)/2 and difference a − b are joints of
    their own, named ``mean`` and ``difference`` (the iCub's eye version and vergence)."""

    joints: tuple[str, str]
    mean: str
    difference: str
    where: str = ""
    robot_id: str = ""


@dataclass(frozen=True)
class FallPlan:
    """A fall: |angle| of the base beyond ``threshold``; optionally a reset of the robot.

    Args:
        angle: ``"pitch"`` (about the body y axis) or ``"roll"`` (about x).
        threshold: fall angle (rad).
        reset: put the robot back at its spawn pose after a fall (NRP RESET_ROBOT_POSE).
        reset_tilt: the reset pose is tilted by U(−reset_tilt, reset_tilt) (rad) about the
            same axis, drawn from the world's seeded stream ``world.reset``.
    """

    angle: Literal["pitch", "roll"] = "pitch"
    threshold: float = 0.5
    reset: bool = True
    reset_tilt: float = 0.0
    where: str = ""


@dataclass(frozen=True)
class PushPlan:
    """A force on ``link`` at its centre of mass, in the world frame.

    Args:
        at: start time (s of simulated time).
        duration: how long the force acts (s).
        force: (fx, fy, fz) in N, world frame.
        link: the link pushed.
        repeat: optional period (s): the push recurs at ``at + k·repeat``.
    """

    at: float
    duration: float
    force: tuple[float, float, float]
    link: str
    repeat: float | None = None
    where: str = ""


@dataclass(frozen=True)
class ShapePlan:
    """One box (``size`` = x y z extents), cylinder (radius, length along z) or sphere
    (radius) of a static model, in m, at ``xyz``/``rpy`` in the model frame; ``material`` is a
    Gazebo material name (``bibikit.vocabulary.GAZEBO_MATERIALS``)."""

    name: str
    geometry: Literal["box", "cylinder", "sphere"]
    size: tuple[float, ...]
    xyz: Vector = (0.0, 0.0, 0.0)
    rpy: Vector = (0.0, 0.0, 0.0)
    material: str = "Gazebo/Grey"
    collide: bool = True


@dataclass(frozen=True)
class StaticModelPlan:
    """A fixed model of the world at ``xyz`` (m) / ``rpy`` (rad), named as the NRP named it."""

    name: str
    shapes: tuple[ShapePlan, ...]
    xyz: Vector = (0.0, 0.0, 0.0)
    rpy: Vector = (0.0, 0.0, 0.0)
    where: str = ""


@dataclass(frozen=True)
class ModelStatesPlan:
    """Every model's pose on ``topic`` (gazebo_msgs/ModelStates); the robot is listed under
    its robot id."""

    topic: str = MODEL_STATES_TOPIC


@dataclass(frozen=True)
class WorldPlan:
    """Everything the world builds: physics settings, terrain, robot, ports and events.

    Args:
        robot: the (first) robot model and spawn pose.
        robots: more robots (an experiment with several bodies); their sensors and
            actuators name them by ``robot_id``.
        physics_step_ms: physics substep (ms); every control period must be a multiple of it.
        gravity: (m/s²) in the world frame.
        solver_iterations: pybullet constraint-solver iterations per step.
        ground_visual: draw the ground plane (pybullet's checkered default visual).
        ground_friction: lateral friction coefficient of the ground (Bullet multiplies it
            with each link's own coefficient).
        ground_height: z of the ground plane (m).
        arena: optional four walls.
        models: static models (walls, screens), built after the ground and walls.
        imus, joint_states, base_poses, cameras, lasers, odometries: sensors, each on its
            own topic.
        model_states: publish every model's pose.
        diff_drives, joint_motors: actuators, each listening on its own topic.
        falls, pushes: events.
        joint_pairs: virtual joints, the mean and difference of two joints, that joint
            states and joint motors may name.
        files_root: the spec's folder: where models spawned at run time may read meshes.
    """

    robot: RobotPlan
    physics_step_ms: float = 4.0
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)
    solver_iterations: int = 50
    ground_friction: float = 1.0
    ground_visual: bool = True
    ground_height: float = 0.0
    arena: ArenaPlan | None = None
    models: tuple[StaticModelPlan, ...] = ()
    imus: tuple[ImuPlan, ...] = ()
    joint_states: tuple[JointStatesPlan, ...] = ()
    base_poses: tuple[BasePosePlan, ...] = ()
    cameras: tuple[CameraPlan, ...] = ()
    model_states: ModelStatesPlan | None = None
    diff_drives: tuple[DiffDrivePlan, ...] = ()
    joint_motors: tuple[JointMotorPlan, ...] = ()
    falls: tuple[FallPlan, ...] = ()
    pushes: tuple[PushPlan, ...] = ()
    joint_pairs: tuple[JointPairPlan, ...] = ()
    files_root: Path | None = None
    lasers: tuple[LaserPlan, ...] = ()
    odometries: tuple[OdometryPlan, ...] = ()
    robots: tuple[RobotPlan, ...] = ()
