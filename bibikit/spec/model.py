"""The experiment data model: one pydantic tree for both spellings (NRP XML and YAML).

The tree mirrors the NRP's two files: :class:`Experiment` is the ExD (``.exc``) part and
:class:`Bibi` the brain-body integration (``.bibi``) part; :class:`SpecModel` holds both. NRP
elements keep their NRP meaning; what the NRP cannot say (declarative brain, pybullet world,
robot sensors and actuators, events, declarative transfer functions, recording) is a bibikit
extension. Field names are the YAML keys (docs/spec.md gives the XML mapping). Units: time in
ms inside the brain and BIBI (``timestep``, ``resolution``, ``delay``), seconds for experiment
time (``timeout``, events), SI elsewhere (m, rad, N, N·m); neuron and synapse parameters use
NEST's names and units. Every model forbids unknown keys, so a typo is an error.
"""

from typing import Literal, Self

from pydantic import Field, model_validator

from bibikit.spec.model_body import (  # noqa: F401 (the model's names, in one namespace)
    Actuators,
    BasePose,
    Body,
    Camera,
    DiffDrive,
    Imu,
    ImuNoise,
    JointActuator,
    JointPair,
    JointPositionActuator,
    JointStates,
    Laser,
    Odometry,
    Robot,
    Sensors,
)
from bibikit.spec.model_brain import (  # noqa: F401 (the model's names, in one namespace)
    AllToAll,
    Bounds,
    Brain,
    BrainModel,
    ClippedGauss,
    Connector,
    ConnectorBase,
    CountSelector,
    Explicit,
    FixedIndegree,
    FixedOutdegree,
    FromFile,
    Gauss,
    ListSelector,
    NeuronRef,
    NeuronRefField,
    Normal,
    NormalClipped,
    OneToOne,
    Pair,
    PairwiseBernoulli,
    Population,
    PopulationSelector,
    Projection,
    RangeSelector,
    Synapse,
    Uniform,
    Value,
    VolumeTransmitter,
    WeightValue,
    WeightsRef,
)
from bibikit.spec.model_nrpcore import NrpCore
from bibikit.spec.model_tf import (  # noqa: F401 (the model's names, in one namespace)
    DataFile,
    Device,
    DopamineRule,
    GaussianEncoder,
    Multiplier,
    PythonTF,
    SignalTF,
    Term,
    TransferFunction,
    TwistDecoder,
    XmlTF,
)
from bibikit.spec.nodes import (  # noqa: F401 (the model's names, in one namespace)
    MAX_SEED,
    Node,
    NonNegative,
    Positive,
    Vector3,
)
from bibikit.vocabulary import (
    GAZEBO_MATERIALS,
    METRICS,
    MODEL_STATES_TOPIC,
    RECORDING_LEVELS,
    Mode,
)


class ConfFile(Node):
    """An NRP frontend configuration file (3d-settings, brainvisualizer, ...); kept, unused."""

    src: str = Field(description="File path, relative to the spec folder.")
    type: str = Field(description="NRP configuration type, e.g. '3d-settings', 'retina'.")


class RobotPose(Node):
    """Spawn pose of one robot (NRP ``robotPose``)."""

    robot_id: str | None = Field(
        None, description="Robot id (matches a body's robot_id); none matches any robot."
    )
    x: float = Field(description="Position x (m).")
    y: float = Field(description="Position y (m).")
    z: float = Field(description="Position z (m).")
    roll: float | None = Field(None, description="Roll (rad) [0].")
    pitch: float | None = Field(None, description="Pitch (rad) [0].")
    yaw: float | None = Field(None, description="Yaw (rad) [0].")
    ux: float | None = Field(None, description="Deprecated NRP axis-angle axis x.")
    uy: float | None = Field(None, description="Deprecated NRP axis-angle axis y.")
    uz: float | None = Field(None, description="Deprecated NRP axis-angle axis z.")
    theta: float | None = Field(None, description="Deprecated NRP axis-angle angle (rad).")


class Ground(Node):
    """The ground plane of the pybullet world."""

    friction: NonNegative = Field(1.0, description="Lateral friction coefficient [1.0].")
    height: float = Field(
        0.0, description="Height of the ground plane (m) [0]: a world whose floor the NRP "
        "put above or below z = 0 (robots spawned at its height) raises or lowers it.")
    visual: bool = Field(
        True, description="Draw pybullet's checkered ground plane [true]; cameras render it "
        "too (a few ms a frame): a world whose floor is a static model turns it off."
    )


class Walls(Node):
    """A square arena of four walls centred on the origin."""

    half_extent: Positive = Field(description="Distance from the centre to each wall (m).")
    height: Positive = Field(description="Wall height (m).")
    thickness: Positive = Field(0.05, description="Wall thickness (m) [0.05].")


_SIZES = {"box": 3, "cylinder": 2, "sphere": 1}


class Shape(Node):
    """One box, cylinder or sphere of a static model: a named visual (as the NRP world names
    it, e.g. ``screen_glass``) and, unless ``collide`` is false, a collision shape."""

    name: str = Field(description="Visual name, unique within its model.")
    geometry: Literal["box", "cylinder", "sphere"] = Field(description="Shape kind.")
    size: list[Positive] = Field(
        description="box: x y z extents; cylinder: radius length (along z); sphere: radius (m)."
    )
    xyz: Vector3 = Field((0.0, 0.0, 0.0), description="Position in the model frame (m).")
    rpy: Vector3 = Field((0.0, 0.0, 0.0), description="Roll, pitch, yaw in the model (rad).")
    material: str = Field("Gazebo/Grey", description="Gazebo material name [Gazebo/Grey].")
    collide: bool = Field(True, description="Also a collision shape [true].")

    @model_validator(mode="after")
    def _sizes(self) -> Self:
        if len(self.size) != _SIZES[self.geometry]:
            raise ValueError(f"a {self.geometry} takes {_SIZES[self.geometry]} size value(s), "
                             f"got {len(self.size)}")
        if self.material not in GAZEBO_MATERIALS:
            raise ValueError(f"unknown material '{self.material}'; known: "
                             f"{', '.join(GAZEBO_MATERIALS)}")
        return self


class StaticModel(Node):
    """A fixed model of the world (walls, screens, furniture), named as in the NRP world so
    state machines and transfer functions find it by that name."""

    name: str = Field(description="Model name, unique in the world.")
    xyz: Vector3 = Field((0.0, 0.0, 0.0), description="Model position in the world (m).")
    rpy: Vector3 = Field((0.0, 0.0, 0.0), description="Model roll, pitch, yaw (rad).")
    shapes: list[Shape] = Field(min_length=1, description="Its shapes.")


class ModelStates(Node):
    """Every model's pose published as gazebo_msgs/ModelStates, as the NRP's Gazebo did."""

    topic: str = Field(MODEL_STATES_TOPIC, description=f"Topic [{MODEL_STATES_TOPIC}].")


class World(Node):
    """The pybullet world (bibikit extension; replaces the NRP's Gazebo world SDF)."""

    physics_step: Positive = Field(4.0, description="Physics step (ms) [4].")
    gravity: Vector3 = Field((0.0, 0.0, -9.81), description="Gravity (m/s², world frame).")
    solver_iterations: int = Field(50, gt=0, description="Constraint solver iterations [50].")
    ground: Ground = Field(default_factory=Ground, description="The ground plane.")
    walls: Walls | None = Field(None, description="Optional arena walls.")
    models: list[StaticModel] = Field([], description="Static models.")
    model_states: ModelStates | None = Field(None, description="Publish model states.")


class Environment(Node):
    """NRP ``environmentModel``: the world and the robots' spawn poses."""

    src: str | None = Field(
        None, description="NRP Gazebo world SDF: bibikit runs its stand-in where it has one "
        "(virtual_room/virtual_room.sdf, empty_world/empty_world.sdf, ...); others: warning."
    )
    model: str | None = Field(None, description="NRP custom environment name.")
    robot_poses: list[RobotPose] = Field([], description="Spawn poses.")
    world: World | None = Field(
        None, description="bibikit pybullet world (on an NRP world with a stand-in: the "
        "fields that replace the stand-in's).")


class VisualPose(RobotPose):
    """Pose of the NRP frontend-only visual model (a robot pose's fields)."""


class VisualModel(Node):
    """NRP ``visualModel``: a frontend-only mesh; kept, unused."""

    src: str
    scale: float | None = None
    visual_pose: VisualPose | None = None


class SrcRef(Node):
    """An NRP element that only names a file (``skinModel``, ``rosLaunch``)."""

    src: str


class BibiConf(Node):
    """NRP ``bibiConf``: the BIBI file of this experiment."""

    src: str = Field(description="BIBI file (.bibi or YAML), relative to the spec folder.")
    processes: int | None = Field(None, gt=0, description="NRP MPI processes (ignored) [1].")


class StateMachine(Node):
    """NRP SMACH state machine (``xsi:type="SMACHStateMachine"``), stepped once per control
    period (``bibikit.statemachine``)."""

    id: str = Field(description="Unique state machine id.")
    src: str = Field(description="Python .exd script defining ``sm``.")


class Point3(Node):
    """A point (m)."""

    x: float
    y: float
    z: float


class CameraPose(Node):
    """NRP initial frontend camera; kept, unused."""

    camera_position: Point3
    camera_look_at: Point3


class GzBridgeSettings(Node):
    """NRP frontend pose-relay thresholds; kept, unused."""

    pose_update_delta_translation: float | None = None
    pose_update_delta_rotation: float | None = None
    pose_update_early_threshold: float | None = None


class Fall(Node):
    """Detect a fall when |angle| exceeds a threshold, and optionally reset the robot."""

    robot_id: str = Field("robot", description="Robot watched [robot].")
    angle: Literal["pitch", "roll"] = Field("pitch", description="Which tilt angle [pitch].")
    threshold: Positive = Field(0.5, description="Fall threshold on |angle| (rad) [0.5].")
    reset: bool = Field(True, description="Reset the robot upright after a fall [true].")
    reset_tilt: NonNegative = Field(
        0.0, description="Reset pitch drawn from U(-reset_tilt, reset_tilt) (rad) [0]."
    )


class Push(Node):
    """A force applied to a robot link for a while, optionally repeated."""

    at: NonNegative = Field(description="Start time (s, simulated).")
    duration: Positive = Field(description="How long the force acts (s).")
    force: Vector3 = Field(description="Force (N, world frame).")
    robot_id: str = Field("robot", description="Robot pushed [robot].")
    link: str | None = Field(None, description="Link name [the base link].")
    repeat: Positive | None = Field(None, description="Repeat period (s) [no repeat].")


class Events(Node):
    """Experiment events (bibikit extension; the NRP used SMACH state machines)."""

    fall: Fall | None = Field(None, description="Fall detection and reset.")
    pushes: list[Push] = Field([], description="Perturbations.")


class Condition(Node):
    """One condition of the success criterion: a metric of the recorded run, over the whole
    run or a window at its start or end, within bounds (inclusive)."""

    metric: Literal[METRICS] = Field(  # type: ignore[valid-type]
        description="falls (count), pitch_rms (rad) or gyro_rms (pitch rate, rad/s)."
    )
    first: Positive | None = Field(None, description="Window: the first N s of the run.")
    last: Positive | None = Field(None, description="Window: the last N s of the run.")
    min: float | None = Field(None, description="Lowest passing value.")
    max: float | None = Field(None, description="Highest passing value.")

    @model_validator(mode="after")
    def _window_and_bounds(self) -> Self:
        if self.first is not None and self.last is not None:
            raise ValueError("give one window, 'first' or 'last', not both")
        if self.min is None and self.max is None:
            raise ValueError("give a bound, 'min' or 'max' (or both)")
        return self


class Success(Node):
    """What it means for the experiment to have worked (bibikit extension; the NRP judged
    with experimentEvaluation state machines): every condition must hold."""

    conditions: list[Condition] = Field(min_length=1)


class Experiment(Node):
    """The ExD part: what the experiment is, its world, robots' poses, seed and events."""

    name: str = Field(description="Experiment title.")
    thumbnail: str | None = Field(None, description="NRP thumbnail image; kept, unused.")
    description: str = Field("", description="What the experiment shows.")
    tags: list[str] = Field([], description="Keywords.")
    timeout: Positive | None = Field(None, description="Run duration (s) [until stopped].")
    timeout_time: Literal["simulation", "real"] | None = Field(
        None, description="NRP timeout clock; bibikit uses simulated time."
    )
    configurations: list[ConfFile] = Field([])
    maturity: Literal["development", "production"] | None = None
    environment: Environment | None = Field(None, description="World and spawn poses.")
    visual_model: VisualModel | None = None
    skin_model: SrcRef | None = None
    bibi_conf: BibiConf | None = Field(None, description="Reference to the BIBI file.")
    experiment_control: list[StateMachine] = Field([])
    experiment_evaluation: list[StateMachine] = Field([])
    camera_pose: CameraPose | None = None
    ros_launch: SrcRef | None = None
    seed: int = Field(0, ge=0, le=MAX_SEED, description="Experiment seed (NRP rngSeed) [0].")
    physics_engine: Literal["ode", "opensim"] | None = None
    gzbridge_settings: GzBridgeSettings | None = None
    clone_date: str | None = None
    events: Events | None = Field(None, description="bibikit events.")
    success: Success | None = Field(None, description="bibikit success criterion.")


class Recording(Node):
    """How much to record, and what besides spikes (recorded for every population at level
    ``full``)."""

    level: Literal[RECORDING_LEVELS] = Field(  # type: ignore[valid-type]
        "full", description="full: everything; summary: the robot's sensors, commands and "
        "pose and the events (enough for success criteria, for sweeps); events: the events "
        "only [full].")
    voltages: list[str] = Field([], description="Populations (V_m).")
    weights: list[str] = Field([], description="Projections.")
    every: int = Field(1, gt=0, description="Record every N control periods [1].")
    images_every: int = Field(
        10, ge=0, description="Record every Nth frame of each camera; 0: none [10]."
    )


class Bibi(Node):
    """The BIBI part: control period, brain, bodies, transfer functions, recording."""

    timestep: Positive = Field(20.0, le=3_600_000, description="Control period (ms) [20].")
    brain_model: BrainModel | None = Field(None, description="NRP brain file and views.")
    brain: Brain | None = Field(None, description="bibikit declarative brain.")
    bodies: list[Body] = Field([], description="Robots.")
    mode: Literal[tuple(m.value for m in Mode)] | None = Field(  # type: ignore[valid-type]
        None, description="NRP simulation mode."
    )
    ext_robot_controller: str | None = Field(None, description="NRP shell script; not run.")
    configurations: list[ConfFile] = Field([])
    transfer_functions: list[TransferFunction] = Field([])
    data_files: list[DataFile] = Field(
        [], description="CSV or .npy files the transfer functions read.")
    recording: Recording | None = None


class SpecModel(Node):
    """A whole spec: the ExD part and the BIBI part (either may be absent alone), or the
    experiment and an NRP-core simulation config (``nrp_core``) instead of the BIBI."""

    experiment: Experiment | None = None
    bibi: Bibi | None = None
    nrp_core: NrpCore | None = Field(None, description="An NRP-core simulation config "
                                     "(docs/nrp_core.md).")
