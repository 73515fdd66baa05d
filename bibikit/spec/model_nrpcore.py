"""The NRP-core part of the model: a ``simulation_config.json`` as bibikit holds it.

NRP-core (the NRP 4 line) describes an experiment as engines, each stepping at its own
``EngineTimestep``, and the Python functions that pass datapacks between them. Every key of
NRP-core's schemas has a field here, named as NRP-core names it in snake case
(``EngineTimestep`` → ``engine_timestep``); the NRP-core name is each field's ``x-nrp-core``
(in ``schemas/``), which is how :mod:`bibikit.spec.nrpcore.convert` reads and writes the JSON
spelling. Keys for processes, servers and networks are kept, so a config converts back as it
was, and bibikit says at validate what it does instead (one process, no network). The
experiment's name, description and timeout (``SimulationName``, ``SimulationDescription``,
``SimulationTimeout``) are the ``experiment`` part's; ``recording`` is bibikit's own.
"""

from typing import Any, Literal

from pydantic import Field

from bibikit.spec.nodes import Node, Positive
from bibikit.vocabulary import RECORDING_LEVELS

NRP_KEY = "x-nrp-core"
"""The field metadata (and JSON Schema keyword) naming a field's NRP-core key."""


def key(nrp: str, default: Any = ..., description: str = "", **kwargs: Any) -> Any:
    """A field spelled ``nrp`` in NRP-core's JSON."""
    return Field(default, description=description, json_schema_extra={NRP_KEY: nrp}, **kwargs)


class LaunchCommand(Node):
    """NRP-core ``LaunchCommand``: how a process is started (kept; bibikit starts none)."""

    launch_type: str | None = key("LaunchType", None, "BasicFork, EmptyLaunchCommand or "
                                  "DockerLauncher.")
    docker_daemon_address: str | None = key("DockerDaemonAddress", None, "Docker server.")
    image_name: str | None = key("ImageName", None, "Docker image.")
    upload_folder: str | None = key("UploadFolder", None, "Folder uploaded to the container.")
    print_logs: bool | None = key("PrintLogs", None, "Print the container's output.")


class GazeboSdfModel(Node):
    """NRP-core ``GazeboSDFModel``: a model spawned into the Gazebo world."""

    name: str = key("Name", description="Model name.")
    file: str = key("File", description="SDF file of the model, relative to the config.")
    init_pose: str = key("InitPose", "0 0 0 0 0 0", "Initial pose 'x y z roll pitch yaw' "
                         "(m, rad) [0 0 0 0 0 0].")


class DumpItem(Node):
    """A datapack the DataTransfer engine streams (kept; bibikit records datapacks itself)."""

    name: str = key("name", description="Datapack name.")
    network: bool | None = key("network", None, "Stream it to the network.")
    file: bool | None = key("file", None, "Stream it to a file.")


class NrpEngine(Node):
    """One of NRP-core's ``EngineConfigs``: its base keys, then those of each engine type
    (which keys an engine may have depends on its ``engine_type``)."""

    engine_name: str = key("EngineName", description="Engine name, unique.")
    engine_type: str = key("EngineType", description="nest_json, python_json, python_grpc, "
                           "py_sim, gazebo_grpc, gazebo_json, ...")
    engine_proc_cmd: str | None = key("EngineProcCmd", None, "Process command (not run).")
    engine_proc_start_params: list[str] | None = key("EngineProcStartParams", None,
                                                     "Process arguments (not run).")
    engine_env_params: list[str] | None = key("EngineEnvParams", None,
                                              "Process environment (not run).")
    engine_launch_command: LaunchCommand | None = key("EngineLaunchCommand", None,
                                                      "Process launcher (not run).")
    engine_timestep: Positive = key("EngineTimestep", 0.01, "Engine timestep (s) [0.01].")
    engine_command_timeout: float | None = key("EngineCommandTimeout", None,
                                               "Wall-clock wait for a step (s; unused).")
    engine_extra_configs: dict[str, Any] | None = key("EngineExtraConfigs", None,
                                                      "Engine-specific settings.")
    # the communication protocols (JSON over REST, gRPC)
    server_address: str | None = key("ServerAddress", None, "Server address (unused).")
    registration_server_address: str | None = key("RegistrationServerAddress", None,
                                                  "Registration address (unused).")
    protobuf_packages: list[str] | None = key("ProtobufPackages", None,
                                              "Protobuf packages exchanged (unused).")
    protobuf_plugins_path: str | None = key("ProtobufPluginsPath", None, "(unused).")
    # python_json, python_grpc, py_sim
    python_file_name: str | None = key("PythonFileName", None,
                                       "The engine's Python script (its Script class).")
    server_options: str | None = key("ServerOptions", None, "gunicorn options (unused).")
    simulator: Literal["Opensim", "OpenAI", "Mujoco", "Bullet"] | None = key(
        "Simulator", None, "py_sim: the simulator (bibikit runs Bullet).")
    world_file_name: str | None = key("WorldFileName", None, "py_sim: the model file.")
    visualizer: bool | None = key("Visualizer", None, "py_sim: show the simulator's window.")
    # nest_json, nest_server
    nest_init_file_name: str | None = key("NestInitFileName", None,
                                          "The PyNEST script that builds the network.")
    nest_rng_seed: int | None = key("NestRNGSeed", None, "NEST seed (bibikit draws from the "
                                    "experiment seed).")
    nest_server_host: str | None = key("NestServerHost", None, "nest-server host.")
    nest_server_port: int | None = key("NestServerPort", None, "nest-server port.")
    mpi_procs: int | None = key("MPIProcs", None, "NEST MPI processes.")
    # gazebo_grpc, gazebo_json
    gazebo_world_file: str | None = key("GazeboWorldFile", None, "The Gazebo world (SDF).")
    gazebo_sdf_models: list[GazeboSdfModel] | None = key("GazeboSDFModels", None,
                                                          "Models spawned into the world.")
    gazebo_plugins: list[str] | None = key("GazeboPlugins", None, "Gazebo system plugins.")
    gazebo_rng_seed: int | None = key("GazeboRNGSeed", None, "Gazebo seed (bibikit draws "
                                      "from the experiment seed).")
    world_load_time: int | None = key("WorldLoadTime", None, "Wall-clock wait (s; unused).")
    # edlut_grpc_engine
    network_file: str | None = key("NetworkFile", None, "EDLUT network.")
    weights_file: str | None = key("WeightsFile", None, "EDLUT weights.")
    num_threads: int | None = key("NumThreads", None, "EDLUT threads.")
    sensorial_delay: float | None = key("SensorialDelay", None, "EDLUT sensorial delay.")
    save_weights_period: float | None = key("SaveWeightsPeriod", None, "EDLUT weight saving.")
    # datatransfer_grpc_engine
    mqtt_broker: str | None = key("MQTTBroker", None, "MQTT broker.")
    data_directory: str | None = key("dataDirectory", None, "Where streamed files go.")
    mqtt_prefix: str | None = key("MQTTPrefix", None, "MQTT topic prefix.")
    simulation_id: str | None = key("simulationID", None, "MQTT simulation id.")
    stream_data_pack_message: bool | None = key("streamDataPackMessage", None,
                                                "Stream whole datapack messages.")
    dumps: list[DumpItem] | None = key("dumps", None, "Datapacks streamed.")


class FunctionConfig(Node):
    """A transceiver, preprocessing or status function file (NRP-core ``TransceiverFunction``
    schema)."""

    name: str = key("Name", description="Function name.")
    file_name: str = key("FileName", description="Python file, relative to the config.")
    is_active: bool = key("IsActive", True, "Run it [true].")


class ProcessLauncher(Node):
    """An NRP-core ``ExternalProcesses`` entry (not run by bibikit)."""

    proc_cmd: str = key("ProcCmd", description="Command.")
    proc_start_params: list[str] | None = key("ProcStartParams", None, "Arguments.")
    proc_env_params: list[str] | None = key("ProcEnvParams", None, "Environment.")
    launch_command: LaunchCommand | None = key("LaunchCommand", None, "Launcher.")


class EventLoopConfig(Node):
    """NRP-core ``EventLoop`` settings (bibikit runs the FTI loop)."""

    timeout: float | None = key("Timeout", None, "Event loop timeout (s).")
    timestep: float | None = key("Timestep", None, "Event loop period (s).")
    timestep_warn_threshold: float | None = key("TimestepWarnThreshold", None, "(s).")
    execution_mode: Literal["AllNodes", "OutputDriven"] | None = key("ExecutionMode", None,
                                                                    "Execution mode.")


class RosNode(Node):
    """NRP-core ``ROSNode`` (bibikit starts no ROS node)."""

    node_name: str | None = key("NodeName", None, "ROS node name.")


class MqttClient(Node):
    """NRP-core ``MQTTNode`` (bibikit connects to no broker)."""

    mqtt_broker: str | None = key("MQTTBroker", None, "Broker address.")
    client_name: str | None = key("ClientName", None, "Client name.")


class DataPackRef(Node):
    """A datapack, by its engine and name (NRP-core's ``DataPackIdentifier``)."""

    engine: str = Field(description="Engine name.")
    name: str = Field(description="Datapack name.")


class NrpCoreRecording(Node):
    """What an NRP-core experiment records besides spikes, the robot and the events
    (bibikit extension; the JSON spelling holds it under ``bibikit.recording``)."""

    level: Literal[RECORDING_LEVELS] = Field(  # type: ignore[valid-type]
        "full", description="full: everything; summary: the robot and the events, the "
        "datapacks and the status function's values; events: the events only [full].")
    datapacks: list[DataPackRef] | Literal["all"] = Field(
        "all", description="The datapacks to record each time they are read from an engine, "
        "made by a function or sent to an engine: 'all' (camera images as their size only) "
        "or a list, which may name datapacks no function asks for [all].")
    images_every: int = Field(10, ge=0, description="Record every Nth frame of each camera; "
                              "0: none [10].")


class NrpCore(Node):
    """An NRP-core simulation config (``simulation_config.json``)."""

    simulation_loop: Literal["FTILoop", "EventLoop"] = key(
        "SimulationLoop", "FTILoop", "FTILoop (what bibikit runs) or EventLoop [FTILoop].")
    data_pack_processor: Literal["tf", "cg"] = key(
        "DataPackProcessor", "tf", "tf: the datapack processing functions (what bibikit "
        "runs); cg: a computational graph [tf].")
    process_launcher_type: str | None = key("ProcessLauncherType", None, "(unused).")
    engine_configs: list[NrpEngine] = key("EngineConfigs", [], "The engines.")
    external_processes: list[ProcessLauncher] = key("ExternalProcesses", [],
                                                    "More processes (not run).")
    data_pack_processing_functions: list[FunctionConfig] = key(
        "DataPackProcessingFunctions", [], "Transceiver and preprocessing function files.")
    status_function: FunctionConfig | None = key("StatusFunction", None,
                                                 "The status function file.")
    computational_graph: list[str] = key("ComputationalGraph", [],
                                         "Computational graph files (not run).")
    event_loop: EventLoopConfig | None = key("EventLoop", None, "Event loop settings.")
    ros_node: RosNode | None = key("ROSNode", None, "A ROS node (not started).")
    mqtt_node: MqttClient | None = key("MQTTNode", None, "An MQTT client (not started).")
    function_arguments_passing_method: Literal["value", "reference"] = key(
        "FunctionArgumentsPassingMethod", "value", "How functions get datapacks [value].")
    recording: NrpCoreRecording = Field(default_factory=NrpCoreRecording,
                                        description="bibikit: what is recorded.")

