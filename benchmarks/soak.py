"""Soak: one hour of simulated time of the (gain) self-balancing experiment with full recording
(voltages and weights every period), restricted as a shared spec runs, sampling the
process's resident memory and the recording's size once a simulated minute.

    python benchmarks/soak.py [--minutes 60] [--json]

Resident memory must stay flat: ``rss_growth`` = (RSS at the last minute − RSS at minute 10)
/ RSS at minute 10 (the brief: < 10 %). The recording must stream to disk: its size grows
linearly (``recording_linearity``: the largest deviation of a sampled size from the straight
line through the first and last sample, as a fraction of the last). Last line with
``--json``: ``{"minutes": …, "rss_mb": […], "recording_mb": […], "rss_growth": …,
"recording_linearity": …, "wall_s": …, "rtf": …}``. Linux (reads /proc/self/statm).
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path

from bibikit.runtime import Experiment

SPEC = (Path(__file__).resolve().parents[1] / "specs" / "self_balancing_gain"
        / "self_balancing_gain.exc")
FULL_RECORDING = ("bibi.recording.every=1",)
MINUTE_NS = 60 * 10**9
FIRST_COUNTED_MINUTE = 10


def resident_mb() -> float:
    """This process's resident set size (MB)."""
    with open("/proc/self/statm", "rb") as statm:
        return int(statm.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def soak(minutes: int, out: Path) -> dict[str, object]:
    """Run ``minutes`` simulated minutes; the samples and what they show."""
    rss: list[float] = []
    size: list[float] = []

    def sample(loop) -> None:
        if loop.now_ns % MINUTE_NS == 0:
            rss.append(round(resident_mb(), 1))
            size.append(round(out.stat().st_size / 2**20, 2))

    started = time.perf_counter()
    with Experiment(SPEC, out=out, duration=minutes * 60.0, overrides=FULL_RECORDING) as run:
        summary = run.run(progress=sample)
    wall = time.perf_counter() - started
    first = rss[min(FIRST_COUNTED_MINUTE, len(rss)) - 1]
    line = [size[0] + (size[-1] - size[0]) * k / max(1, len(size) - 1) for k in range(len(size))]
    return {
        "minutes": minutes,
        "rss_mb": rss,
        "recording_mb": size,
        "rss_growth": (rss[-1] - first) / first,
        "recording_linearity": max(abs(a - b) for a, b in zip(size, line, strict=True))
        / size[-1],
        "final_recording_mb": round(out.stat().st_size / 2**20, 2),
        "wall_s": wall,
        "rtf": summary.sim_time_s / wall,
        "status": summary.status,
        "falls": summary.events.get("fall", 0),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--minutes", type=int, default=60, help="simulated minutes")
    parser.add_argument("--json", action="store_true", help="print the JSON summary last")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        result = soak(args.minutes, Path(tmp) / "soak.mcap")
    print(f"{args.minutes} simulated minutes in {result['wall_s']:.0f} s "
          f"({result['rtf']:.1f}x real time): RSS {result['rss_mb'][0]:.0f} → "
          f"{result['rss_mb'][-1]:.0f} MB (growth from minute {FIRST_COUNTED_MINUTE}: "
          f"{100 * result['rss_growth']:+.1f} %), recording {result['final_recording_mb']} MB "
          f"(off a straight line by at most {100 * result['recording_linearity']:.1f} %)")
    if args.json:
        print(json.dumps(result, sort_keys=True))


if __name__ == "__main__":
    main()
