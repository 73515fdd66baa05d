"""The bodies part of the model: the NRP bodyModel and the robot bibikit loads, with its
sensors and actuators."""

import math
from typing import Self

from pydantic import Field, field_validator, model_validator

from bibikit.spec.nodes import Node, NonNegative, Positive, Vector3
from bibikit.vocabulary import (
    BASE_POSE_TOPIC,
    CAMERA_TOPIC,
    CMD_VEL_TOPIC,
    IMU_TOPIC,
    JOINT_STATES_TOPIC,
    LASER_TOPIC,
    ODOMETRY_TOPIC,
)


class ImuNoise(Node):
    """Gaussian noise standard deviations added to the IMU readings."""

    orientation: NonNegative = Field(0.0, description="Orientation noise (rad) [0].")
    angular_velocity: NonNegative = Field(0.0, description="Gyro noise (rad/s) [0].")
    linear_acceleration: NonNegative = Field(0.0, description="Accelerometer noise (m/s²) [0].")


class Imu(Node):
    """An IMU on a link, published as sensor_msgs/Imu (with roll/pitch/yaw)."""

    name: str = Field("imu", description="Sensor name [imu].")
    link: str | None = Field(None, description="Link carrying it [the base link].")
    topic: str = Field(IMU_TOPIC, description=f"Topic [{IMU_TOPIC}].")
    noise: ImuNoise = Field(default_factory=ImuNoise)


class JointStates(Node):
    """Joint positions and velocities, published as sensor_msgs/JointState."""

    topic: str = Field(JOINT_STATES_TOPIC, description=f"Topic [{JOINT_STATES_TOPIC}].")
    joints: list[str] = Field([], description="Joints [all].")


class BasePose(Node):
    """The base pose in the world, published as geometry_msgs/Pose."""

    topic: str = Field(BASE_POSE_TOPIC, description=f"Topic [{BASE_POSE_TOPIC}].")


class Camera(Node):
    """A camera on a link, rendered headless by pybullet's TinyRenderer and published as
    sensor_msgs/Image (rgb8) at its own rate. It looks along +x of its frame (+z up), the
    frame ``xyz``/``rpy`` from the link's."""

    name: str = Field("camera", description="Sensor name [camera].")
    link: str | None = Field(None, description="Link carrying it [the base link].")
    topic: str = Field(CAMERA_TOPIC, description=f"Topic [{CAMERA_TOPIC}].")
    width: int = Field(160, gt=0, le=4096, description="Image width (pixels) [160].")
    height: int = Field(120, gt=0, le=4096, description="Image height (pixels) [120].")
    horizontal_fov: Positive = Field(
        1.0472, lt=math.pi, description="Horizontal field of view (rad) [1.0472, 60°]."
    )
    rate: Positive = Field(10.0, description="Frames per second of simulated time [10].")
    near: Positive = Field(0.05, description="Near clipping distance (m) [0.05].")
    far: Positive = Field(50.0, description="Far clipping distance (m) [50].")
    xyz: Vector3 = Field((0.0, 0.0, 0.0), description="Position in the link frame (m).")
    rpy: Vector3 = Field((0.0, 0.0, 0.0), description="Roll, pitch, yaw in the link (rad).")
    sees_own_robot: bool = Field(
        False, description="Render the robot carrying the camera too [false: its meshes "
        "would cost more than the rest of a small frame]."
    )


class Laser(Node):
    """A planar laser scanner on a link, published as sensor_msgs/LaserScan at its own rate:
    ``samples`` beams from ``min_angle`` to ``max_angle`` (both included; counter-clockwise
    about the z axis of its frame, 0 along +x), cast by pybullet (one ``rayTestBatch`` a
    scan). A beam that hits nothing within ``range_max`` reads +inf (ROS REP 117)."""

    name: str = Field("laser", description="Sensor name [laser].")
    link: str | None = Field(None, description="Link carrying it [the base link].")
    topic: str = Field(LASER_TOPIC, description=f"Topic [{LASER_TOPIC}].")
    samples: int = Field(360, ge=1, le=16384, description="Beams per scan [360].")
    min_angle: float = Field(-math.pi / 2, ge=-math.pi, le=math.pi,
                             description="Bearing of the first beam (rad) [-π/2].")
    max_angle: float = Field(math.pi / 2, ge=-math.pi, le=math.pi,
                             description="Bearing of the last beam (rad) [π/2].")
    range_min: NonNegative = Field(0.1, description="Nearest range it reads (m) [0.1].")
    range_max: Positive = Field(10.0, description="Farthest range it reads (m) [10].")
    rate: Positive = Field(10.0, description="Scans per second of simulated time [10].")
    noise: NonNegative = Field(
        0.0, description="Standard deviation of Gaussian noise added to each range (m) [0].")
    xyz: Vector3 = Field((0.0, 0.0, 0.0), description="Position in the link frame (m).")
    rpy: Vector3 = Field((0.0, 0.0, 0.0), description="Roll, pitch, yaw in the link (rad).")
    aliases: list[str] = Field(
        default=[], description="More topics the same scans are published on "
        "(an older NRP's name of the topic, which its experiments subscribe to) [none].")

    @model_validator(mode="after")
    def _ranges(self) -> Self:
        if self.max_angle < self.min_angle:
            raise ValueError(f"max_angle {self.max_angle} is below min_angle {self.min_angle}")
        if self.range_max <= self.range_min:
            raise ValueError(f"range_max {self.range_max} m is not above range_min "
                             f"{self.range_min} m")
        return self


class Odometry(Node):
    """The base's pose in the world and its velocity in its own frame, published as
    nav_msgs/Odometry: what a ROS diff-drive controller reports, exact (as Gazebo's with its
    ground-truth source)."""

    topic: str = Field(ODOMETRY_TOPIC, description=f"Topic [{ODOMETRY_TOPIC}].")
    frame_id: str = Field("odom", description="Frame of the pose [odom].")


class Sensors(Node):
    """The robot's sensors."""

    imu: Imu | None = None
    joint_states: JointStates | None = None
    base_pose: BasePose | None = None
    odometry: Odometry | None = None
    camera: Camera | None = None
    cameras: list[Camera] = Field(
        default=[], description="More cameras (the iCub's two eyes), each with a "
        "name and topic of its own [none].")
    laser: Laser | None = None

    def all_cameras(self) -> list[Camera]:
        """``camera`` (if any), then ``cameras``."""
        return [c for c in [self.camera] if c] + list(self.cameras)


class DiffDrive(Node):
    """Differential drive: a geometry_msgs/Twist command to two wheel velocity motors."""

    topic: str = Field(CMD_VEL_TOPIC, description=f"Command topic [{CMD_VEL_TOPIC}].")
    left_joint: str
    right_joint: str
    wheel_radius: Positive = Field(description="Wheel radius (m).")
    wheel_separation: Positive = Field(description="Distance between the wheels (m).")
    max_torque: Positive = Field(description="Motor torque limit per wheel (N·m).")
    max_wheel_speed: Positive | None = Field(None, description="Wheel speed limit (rad/s).")
    max_acceleration: Positive | None = Field(
        None, description="Limit on each wheel's rim acceleration (m/s²): the wheel speeds "
        "ramp to a new command, as a real base's controller does [none: at once].")
    left_followers: list[str] = Field(
        [],
        description="More left wheels, driven at the left wheel's speed (skid steer) [none].",
    )
    right_followers: list[str] = Field(
        [],
        description="More right wheels, driven at the right wheel's speed [none].",
    )


JOINT_PLACEHOLDER = "{joint}"
"""In a joint actuator's topic: one topic per joint, the joint's name in its place."""


class JointActuator(Node):
    """Joint velocity or torque motors commanded from a topic: std_msgs/Float64 (one joint)
    or sensor_msgs/JointState (named joints). A topic with ``{joint}`` in it
    (``/icub/{joint}/vel``) gives every joint a topic of its own."""

    topic: str = Field(description="Command topic; ``{joint}`` in it: one topic per joint.")
    joints: list[str] = Field(min_length=1)
    max_torque: Positive = Field(description="Torque limit (N·m).")

    @field_validator("topic")
    @classmethod
    def _one_placeholder(cls, topic: str) -> str:
        rest = topic.replace(JOINT_PLACEHOLDER, "", 1)
        if "{" in rest or "}" in rest:
            raise ValueError(f"a joint actuator's topic may hold {JOINT_PLACEHOLDER} once and "
                             f"no other braces, got '{topic}'")
        return topic

    def topic_joints(self) -> list[tuple[str, list[str]]]:
        """(topic, the joints it commands): one topic, or one per joint with ``{joint}``."""
        if JOINT_PLACEHOLDER not in self.topic:
            return [(self.topic, list(self.joints))]
        return [(self.topic.replace(JOINT_PLACEHOLDER, joint), [joint]) for joint in self.joints]


class JointPositionActuator(JointActuator):
    """Joint position motors: the command is a target angle (rad), Float64 ``data`` or a
    JointState's ``position``, reached with at most ``max_torque`` and ``max_velocity`` (the
    NRP's Gazebo position controllers)."""

    max_velocity: Positive = Field(description="Speed limit on the way to a target (rad/s).")
    initial_positions: dict[str, float] = Field(
        default={}, description="Where joints start and what they hold until the "
        "first command, and after a reset (rad), by joint name [0].")


class Actuators(Node):
    """The robot's actuators."""

    diff_drive: DiffDrive | None = None
    joint_velocity: JointActuator | None = None
    joint_torque: JointActuator | None = None
    joint_position: JointPositionActuator | None = None


class JointPair(Node):
    """Two joints a and b that also move as a pair: their mean (a + b)/2 and difference a − b
    are joints of their own, which joint states report and joint actuators command (the
    iCub's eye version and vergence of its two eye pans)."""

    joints: tuple[str, str] = Field(description="The joints a and b.")
    mean: str = Field(description="Name of the virtual joint (a + b)/2.")
    difference: str = Field(description="Name of the virtual joint a − b.")


class Robot(Node):
    """The robot as bibikit loads it (extension of the NRP bodyModel)."""

    model: str | None = Field(
        None,
        description="Robot model: a URDF .urdf, SDF .sdf or MJCF .xml file in the spec folder, "
        "or a robot of bibikit's library by name (bibikit_balancer) or file "
        "(bibikit_balancer/balancer.sdf) [the stand-in for the body's NRP model, whose "
        "fields the ones given here replace].",
    )
    base_link: str | None = Field(None, description="Base link name [the model's root].")
    fixed_base: bool = Field(
        False, description="Weld the model's root link to the world at its spawn pose (a URDF "
        "model; the NRP's iCub stands so) [false].")
    sensors: Sensors = Field(default_factory=Sensors)
    actuators: Actuators = Field(default_factory=Actuators)
    joint_pairs: list[JointPair] = Field(
        default=[], description="Virtual joints: the mean and difference of two "
        "joints [none].")

    def virtual_joints(self) -> list[str]:
        """The names of the joint pairs' virtual joints."""
        return [name for pair in self.joint_pairs for name in (pair.mean, pair.difference)]


class Body(Node):
    """NRP ``bodyModel``: one robot."""

    robot_id: str = Field("robot", description="Robot id [robot].")
    src: str | None = Field(
        None, description="NRP robot SDF (or zip): bibikit runs its stand-in where it has one "
        "(husky_model/model.sdf); others need a robot.")
    model: str | None = Field(None, description="NRP custom model name.")
    is_custom: bool | None = None
    robot: Robot | None = Field(None, description="bibikit robot.")
