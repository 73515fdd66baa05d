"""``bibikit run`` and ``replay``: commands that run experiments.

Heavy modules (the runtime, pybullet, engines) are imported inside the commands so that the
spec commands stay fast.
"""

from __future__ import annotations

import json
import sys
from argparse import ArgumentParser
from pathlib import Path
from typing import Any

from bibikit.cli import at_least, command, port_number
from bibikit.errors import UserError
from bibikit.vocabulary import CALL_BUDGET_S, FALL_EVENT, MEMORY_LIMIT_MB

ENGINE_HELP = (
    "Brain engine: numpy (bibikit's built-in engine, compiled by numba) or nest "
    "(NEST 3.10: pip install 'bibikit[nest]')."
)
LIVE_HELP = ("Serve the run live to Foxglove while it runs (a WebSocket server on 127.0.0.1; "
             "the recording is the same).")
TRUST_HELP = ("Run the spec's Python with your full rights (files, processes, network) "
              "instead of the restricted policy: only for a spec whose author you trust.")
SET_HELP = "Override a spec field: dotted.key=VALUE (repeatable)."


def add_run_arguments(parser: ArgumentParser) -> None:
    """The arguments ``run`` and ``sweep`` share: which engine, how long, what overridden."""
    parser.add_argument("path", type=Path, help="The spec: an .exc, a .bibi or a YAML file.")
    parser.add_argument("--engine", default="numpy", help=ENGINE_HELP + " [numpy]")
    parser.add_argument("--set", dest="set_", action="append", default=[], metavar="KEY=VALUE",
                        help=SET_HELP)


def _progress_printer() -> Any:
    """A progress callback for a terminal (simulated time, real-time factor, falls), or None
    when stderr is not a terminal."""
    if not sys.stderr.isatty():
        return None
    import time

    started = time.perf_counter()
    state = {"last": 0.0}

    def show(loop: Any) -> None:
        now = time.perf_counter()
        if now - state["last"] < 0.2 and not loop.done:
            return
        state["last"] = now
        sim = loop.now_ns / 1e9
        total = f" / {loop.plan.duration_ns / 1e9:.2f}" if loop.plan.duration_ns else ""
        rtf = sim / (now - started) if now > started else 0.0
        falls = loop.counts.get(FALL_EVENT, 0)
        print(
            f"\r{sim:8.2f}{total} s  {rtf:6.1f}x real time  falls {falls}",
            end="\n" if loop.done else "",
            file=sys.stderr,
            flush=True,
        )

    return show


def _print_summary(summary: dict[str, Any], as_json: bool) -> None:
    if as_json:
        print(json.dumps(summary, sort_keys=True))
        return
    events = ", ".join(f"{kind} {count}" for kind, count in summary["events"].items()) or "none"
    print(
        f"{summary['status']}: {summary['sim_time_s']:.2f} s simulated in "
        f"{summary['wall_s']:.2f} s ({summary['rtf']:.1f}x real time) on {summary['engine']}\n"
        f"events: {events}\nrecording: {summary['recording']}\ndigest: {summary['digest']}"
    )
    if "profile" in summary:
        print(format_profile(summary["profile"]))


def format_profile(profile: dict[str, Any]) -> str:
    """The stage breakdown as a table: µs per control period and share of the wall time."""
    wall = profile["wall_s"] or 1.0
    lines = [f"time per control period ({profile['periods']} periods):"]
    stages = sorted(profile["stages_s"].items(), key=lambda item: -item[1])
    for name, seconds in stages:
        lines.append(f"  {name:<24} {profile['per_period_us'][name]:9.1f} us "
                     f"{100 * seconds / wall:5.1f} %")
    return "\n".join(lines)


def _run_arguments(parser: ArgumentParser) -> None:
    add_run_arguments(parser)
    parser.add_argument("--seed", type=int, help="Override the experiment seed.")
    parser.add_argument("--duration", type=float,
                        help="Simulated seconds [experiment timeout].")
    parser.add_argument("--out", type=Path, help="Recording to write [<spec name>.mcap].")
    parser.add_argument(
        "--threads", type=at_least(1),
        help="Brain engine threads: NEST's (its results depend on them); with the numpy engine "
        "2 runs its kernel beside the physics, 1 in turn (the same results) [1].")
    parser.add_argument("--gui", action="store_true", help="Open pybullet's window.")
    parser.add_argument("--json", dest="as_json", action="store_true",
                        help="Print the run summary as JSON.")
    parser.add_argument("--profile", action="store_true",
                        help="Time each stage of the loop; add it to the summary.")
    parser.add_argument("--trust", action="store_true", help=TRUST_HELP)
    parser.add_argument(
        "--call-budget", type=at_least(0, float), default=CALL_BUDGET_S,
        help=f"Wall seconds one call of a transfer function may take (0: none) [{CALL_BUDGET_S}].")
    parser.add_argument(
        "--memory-limit", type=at_least(0, float), default=MEMORY_LIMIT_MB,
        help="MB the run's memory may grow while the spec's Python runs (0: none) "
        f"[{MEMORY_LIMIT_MB}].")
    parser.add_argument("--live", action="store_true", help=LIVE_HELP)
    parser.add_argument("--port", type=port_number,
                        help="The live view's port on 127.0.0.1 (0: any free port) [8765].")
    parser.add_argument("--realtime", action="store_true",
                        help="With --live: run no faster than real time.")


@command(_run_arguments, "Run an experiment and record it to one MCAP file.")
def run(path: Path, engine: str, set_: list[str], seed: int | None, duration: float | None,
        out: Path | None, threads: int | None, gui: bool, as_json: bool, profile: bool,
        trust: bool, call_budget: float, memory_limit: float, live: bool, port: int | None,
        realtime: bool) -> None:
    """Run an experiment and record it to one MCAP file."""
    from bibikit.record.live import DEFAULT_PORT
    from bibikit.runtime import Experiment
    from bibikit.sandbox import Limits

    if not live and (port is not None or realtime):
        raise UserError("--port and --realtime go with --live", exit_code=2)
    limits = Limits(call_s=call_budget, memory_mb=memory_limit)
    experiment = Experiment(path, seed=seed, engine=engine, out=out or Path(f"{path.stem}.mcap"),
                            duration=duration, overrides=set_, threads=threads, gui=gui,
                            profile=profile, trust=trust, limits=limits,
                            live=(DEFAULT_PORT if port is None else port) if live else None,
                            realtime=realtime)
    if experiment.live_url is not None:
        print(f"live view: {experiment.live_url} (Foxglove: Open connection, Foxglove "
              "WebSocket)", file=sys.stderr, flush=True)
    with experiment:
        summary = experiment.run(progress=_progress_printer())
    _print_summary(summary.to_dict(), as_json)


def _replay_arguments(parser: ArgumentParser) -> None:
    parser.add_argument("recording", type=Path, help="A recording made by bibikit run.")
    parser.add_argument("--json", dest="as_json", action="store_true",
                        help="Print the result as JSON.")
    parser.add_argument("--trust", action="store_true", help=TRUST_HELP)


@command(_replay_arguments, "Re-run a recording from its attachments and compare the digests.")
def replay(recording: Path, as_json: bool, trust: bool) -> int:
    """Re-run a recording from its attachments alone and check that the digest matches."""
    from bibikit.runtime.replay import replay as replay_recording

    result = replay_recording(recording, trust=trust)
    if as_json:
        print(json.dumps(result, sort_keys=True))
    else:
        verdict = "match" if result["match"] else "MISMATCH"
        if result.get("compared") == "content":
            verdict += (f" (an older recording format: {result['messages']} messages compared "
                        "by content; the replay's digest is of the current format)")
        if not result["complete"]:
            verdict += (f" (the recording was not finished: compared the periods it holds, "
                        f"up to t = {result['until_s']:.3f} s)")
        print(f"{verdict}\nrecorded: {result['recorded']}\nreplayed: {result['replayed']}")
    return 0 if result["match"] else 1


def _weights_arguments(parser: ArgumentParser) -> None:
    parser.add_argument("recording", type=Path, help="A recording with weights in it.")
    parser.add_argument("--out", type=Path, required=True,
                        help="JSON file to write: {projection: [weights]}.")
    parser.add_argument("--at", type=float,
                        help="Simulated time (s) to take them at [the end].")


@command(_weights_arguments, "Save a recording's weights as JSON, to load into a spec.")
def weights(recording: Path, out: Path, at: float | None) -> None:
    """Save the recorded weights, to load into a spec with weight: {from_file: {src: FILE}}."""
    from bibikit.record.weights import recorded_weights
    from bibikit.simtime import s_to_ns

    saved = recorded_weights(recording, None if at is None else s_to_ns(at))
    out.write_text(json.dumps(saved, indent=1) + "\n", encoding="utf-8")
    sizes = ", ".join(f"{name} ({len(values)})" for name, values in saved.items())
    print(f"wrote {out}: {sizes}")
