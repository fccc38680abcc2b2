"""Speed of the ``pamdp`` Python package: one env, the vector env, and ``learn`` against the CLI.

Run from the repository root after ``pip install ./crates/pamdp-py`` (the ``learn`` comparison
also builds and runs ``cargo run --release -- train``)::

    python benchmarks/python_speed.py [--seconds 3] [--skip-learn]

Random actions: a uniformly drawn discrete action with parameters uniform in its box, drawn by
numpy in blocks ahead of time (so the env, not the action sampler, is measured); the single-env
rate through ``env.action_space.sample()`` is printed beside it. A *decision* is a ``step`` that
simulated one; the vector env's next-step autoreset steps simulate nothing and are counted
separately. The reference rates are the gym-goal and gym-platform packages measured on the same
kind of machine (2-core VM): Goal 605 decisions/s, Platform 145 decisions/s.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

import gymnasium as gym
import numpy as np

import pamdp

REFERENCE_DECISIONS_PER_SECOND = {"Goal": 605.0, "Platform": 145.0}
"""gym-goal's and gym-platform's step rates on this kind of machine (uniform-random actions)."""

BLOCK = 4096
"""Random actions drawn at a time."""

LEARN_PRESETS = ("goal-qpamdp-mpdqn", "platform-qpamdp-mpdqn", "goal-qpamdp1-orig", "platform-qpamdp1-orig")
LEARN_EPISODES = 20_000


def random_actions(space_boxes, rng, n):
    """``n`` random ``(index, params)`` pairs for a single env."""
    indices = rng.integers(len(space_boxes), size=n)
    draws = [rng.uniform(box.low, box.high, size=(n, box.shape[0])) for box in space_boxes]
    return [(int(a), draws[a][i]) for i, a in enumerate(indices)]


def random_batches(space_boxes, rng, num_envs, count):
    """``count`` random batched actions in the batched ``Tuple`` layout."""
    return [
        (
            rng.integers(len(space_boxes), size=num_envs),
            tuple(rng.uniform(box.low, box.high, size=(num_envs, box.shape[0])) for box in space_boxes),
        )
        for _ in range(count)
    ]


def single_env(env_id, seconds, sample_from_space):
    """Decisions per second of one ``gym.make`` env (all its default wrappers)."""
    env = gym.make(env_id)
    env.reset(seed=0)
    env.action_space.seed(0)
    boxes = env.action_space[1].spaces
    rng = np.random.default_rng(0)
    decisions, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        actions = [env.action_space.sample() for _ in range(BLOCK)] if sample_from_space else None
        for action in actions if sample_from_space else random_actions(boxes, rng, BLOCK):
            _, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                env.reset()
        decisions += BLOCK
    return decisions / (time.perf_counter() - start)


def vector_env(env_id, num_envs, seconds, threads=1):
    """Decisions and env steps per second of ``gym.make_vec`` on ``threads`` threads."""
    env = gym.make_vec(env_id, num_envs=num_envs, num_threads=threads)
    env.reset(seed=0)
    boxes = env.single_action_space[1].spaces
    batches = random_batches(boxes, np.random.default_rng(0), num_envs, 64)
    decisions = steps = 0
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        for batch in batches:
            infos = env.step(batch)[4]
            decisions += int(infos["_frames"].sum())
            steps += num_envs
    elapsed = time.perf_counter() - start
    return decisions / elapsed, steps / elapsed


def learn_from_python(preset):
    agent = pamdp.QPAMDP(preset=preset, seed=0)
    start = time.perf_counter()
    agent.learn(LEARN_EPISODES)
    return time.perf_counter() - start


def learn_from_the_cli(preset):
    command = ["cargo", "run", "--release", "-q", "--", "train", "--preset", preset, "--seed", "0"]
    command += ["--episodes", str(LEARN_EPISODES)]
    output = subprocess.run(command, check=True, capture_output=True, text=True).stdout
    return json.loads(output.strip().splitlines()[-1])["seconds"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=float, default=3.0, help="measuring time per case")
    parser.add_argument("--repeats", type=int, default=3, help="learn timings per preset (the best is kept)")
    parser.add_argument("--skip-learn", action="store_true", help="skip the learn-versus-CLI comparison")
    args = parser.parse_args()
    results = []
    for name in ("Goal", "Platform"):
        env_id = f"pamdp/{name}-v0"
        reference = REFERENCE_DECISIONS_PER_SECOND[name]
        rate = single_env(env_id, args.seconds, sample_from_space=False)
        sampled = single_env(env_id, args.seconds, sample_from_space=True)
        results.append(
            {
                "case": f"{env_id} gym.make, pre-drawn random actions",
                "decisions_per_s": rate,
                "x_reference": rate / reference,
            }
        )
        results.append(
            {
                "case": f"{env_id} gym.make, env.action_space.sample() each step",
                "decisions_per_s": sampled,
                "x_reference": sampled / reference,
            }
        )
        for num_envs in (64, 256, 1024):
            decisions, steps = vector_env(env_id, num_envs, args.seconds)
            results.append(
                {
                    "case": f"{env_id} gym.make_vec num_envs={num_envs}, one thread",
                    "decisions_per_s": decisions,
                    "env_steps_per_s": steps,
                    "x_reference": decisions / reference,
                }
            )
        cores = os.cpu_count() or 1
        if cores > 1:
            decisions, steps = vector_env(env_id, 1024, args.seconds, threads=cores)
            results.append(
                {
                    "case": f"{env_id} gym.make_vec num_envs=1024, num_threads={cores}",
                    "decisions_per_s": decisions,
                    "env_steps_per_s": steps,
                    "x_reference_per_core": decisions / reference / cores,
                }
            )
    if not args.skip_learn:
        for preset in LEARN_PRESETS:
            python = min(learn_from_python(preset) for _ in range(args.repeats))
            cli = min(learn_from_the_cli(preset) for _ in range(args.repeats))
            results.append(
                {
                    "case": f"learn {preset}, {LEARN_EPISODES} episodes",
                    "python_s": python,
                    "cli_s": cli,
                    "python_over_cli": python / cli,
                }
            )
    for row in results:
        print(json.dumps(row), file=sys.stdout)


if __name__ == "__main__":
    main()
