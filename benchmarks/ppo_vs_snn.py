"""Learning to balance: the spiking network's falls against a PPO agent's, on the same robot,
world and sensors, over the same simulated time.

    pip install 'bibikit[rl]'            # stable-baselines3 (and torch)
    python benchmarks/ppo_vs_snn.py [--duration 300] [--seeds 0-2] [--json]

The SNN is the gain experiment (``specs/self_balancing_gain/self_balancing_gain.exc``: 28 neurons,
dopamine-modulated STDP, online, from its first period): its falls are the recording's fall
events. The agent is stable-baselines3's PPO (its default MLP policy and hyper-parameters)
trained on ``bibikit.gym.SpecEnv`` of the same spec (the world, the IMU with its noise, the
falls; each episode starts as the spec's reset after a fall does, tilted by up to
``reset_tilt``), seeing the IMU pitch, pitch rate and the robot's distance from the start and
setting the forward speed, for as many control periods as the SNN ran: its falls are the
training episodes that ended in a fall. Both are counted per window of simulated time
(``--window`` s). Last line with ``--json``: ``{"snn": {...}, "ppo": {...}, "used": {...}}``
with each side's falls per window for each seed.
"""

from __future__ import annotations

import argparse
import json
import tempfile
from importlib.metadata import version
from pathlib import Path

import numpy as np

SPEC = (Path(__file__).resolve().parents[1] / "specs" / "self_balancing_gain"
        / "self_balancing_gain.exc")
OBSERVATION = ["/robot/imu:pitch", "/robot/imu:angular_velocity.y", "/robot/pose:position.x"]
ACTION = ["/robot/cmd_vel:linear.x"]


def windows(fall_times_s: list[float], duration_s: float, window_s: float) -> list[int]:
    """Falls in each window of ``window_s`` simulated seconds."""
    edges = np.arange(0.0, duration_s + window_s / 2, window_s)
    return np.histogram(fall_times_s, bins=edges)[0].tolist()


def snn_falls(seed: int, duration_s: float, folder: Path) -> list[float]:
    """Fall times (s) of one run of the spiking network."""
    import bibikit

    out = folder / f"snn_{seed}.mcap"
    with bibikit.Experiment(SPEC, seed=seed, duration=duration_s, out=out) as experiment:
        experiment.run()
    events = bibikit.open_recording(out).events()
    return events.loc[events["kind"] == "fall", "time_s"].tolist()


def ppo_falls(seed: int, duration_s: float) -> list[float]:
    """Simulated times (s, summed over episodes) of the falls while PPO trains for
    ``duration_s`` of simulated time."""
    import gymnasium
    from stable_baselines3 import PPO

    import bibikit.gym

    class FallClock(gymnasium.Wrapper):
        """Counts simulated time across episodes and notes when each fall happened."""

        def __init__(self, env: gymnasium.Env) -> None:
            super().__init__(env)
            self.elapsed_s, self.falls = 0.0, []
            self._episode_start = 0.0

        def reset(self, **kwargs):
            self._episode_start = self.elapsed_s
            return self.env.reset(**kwargs)

        def step(self, action):
            observation, reward, terminated, truncated, info = self.env.step(action)
            self.elapsed_s = self._episode_start + info["time_s"]
            if terminated:
                self.falls.append(self.elapsed_s)
            return observation, reward, terminated, truncated, info

    env = FallClock(bibikit.gym.SpecEnv(SPEC, observation=OBSERVATION, action=ACTION))
    periods = int(round(duration_s / 0.02))
    model = PPO("MlpPolicy", env, seed=seed, verbose=0, device="cpu")
    model.learn(total_timesteps=periods)
    env.close()
    return [t for t in env.falls if t <= duration_s]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=300.0, help="simulated seconds")
    parser.add_argument("--window", type=float, default=30.0, help="window (s) of the counts")
    parser.add_argument("--seeds", default="0-2", help="seeds, e.g. 0-2 or 1,4")
    parser.add_argument("--json", action="store_true", help="print the JSON summary last")
    args = parser.parse_args()
    from bibikit.runtime.sweep import parse_seeds

    seeds = parse_seeds(args.seeds)
    result: dict = {"snn": {}, "ppo": {}, "window_s": args.window,
                    "duration_s": args.duration}
    with tempfile.TemporaryDirectory() as tmp:
        for seed in seeds:
            result["snn"][seed] = windows(snn_falls(seed, args.duration, Path(tmp)),
                                          args.duration, args.window)
            result["ppo"][seed] = windows(ppo_falls(seed, args.duration), args.duration,
                                          args.window)
    result["used"] = {"agent": "stable-baselines3 PPO, MlpPolicy, default hyper-parameters",
                      "stable-baselines3": version("stable-baselines3"),
                      "torch": version("torch"), "gymnasium": version("gymnasium"),
                      "observation": OBSERVATION, "action": ACTION}
    print(f"falls per {args.window:g} s of simulated time ({args.duration:g} s, "
          f"seeds {args.seeds}):")
    for side in ("snn", "ppo"):
        for seed, counts in result[side].items():
            print(f"  {side} seed {seed}: {counts} (total {sum(counts)})")
    if args.json:
        print(json.dumps(result, sort_keys=True))


if __name__ == "__main__":
    main()
