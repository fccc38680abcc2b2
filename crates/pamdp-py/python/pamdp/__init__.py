"""pamdp: the parameterized-action benchmarks of Masson, Ranchod & Konidaris (AAAI 2016) and of
the later literature.

Importing the package registers nine Gymnasium environments::

    import gymnasium as gym
    import pamdp

    env = gym.make("pamdp/Platform-v0", action_format="oneof", render_mode="rgb_array")
    env = gym.make("pamdp/HardMove-v0", n_actuators=6)

``pamdp/Goal-v0`` and ``pamdp/Platform-v0`` follow the gym ports (gym-goal, gym-platform);
``pamdp/Goal-orig-v0`` and ``pamdp/Platform-orig-v0`` the paper author's original code.
``pamdp/Moving-v0`` and ``pamdp/Sliding-v0`` are gym-hybrid's, ``pamdp/HardGoal-v0``,
``pamdp/CatchPoint-v0`` and ``pamdp/HardMove-v0`` (``n_actuators``, default 4) HyAR's
(``docs/hybrid-domains.md``). See :mod:`pamdp.envs` for the spaces.

The paper's learners train on them with a stable-baselines3-style interface
(:mod:`pamdp.agents`)::

    agent = pamdp.QPAMDP("pamdp/Platform-orig-v0", seed=0)
    agent.learn(20_000)                     # returns the agent; agent.history holds the record
    action, _ = agent.predict(obs)

and so do the deep baselines of cycraig/MP-DQN (``pamdp.PDQN``, ``pamdp.MPDQN``,
``pamdp.SPDQN``, ``pamdp.PADDPG``), on the gym ports or on a Gymnasium environment of your own
with a parameterized action space (:mod:`pamdp.custom`)::

    agent = pamdp.MPDQN("pamdp/Platform-v0", seed=0).learn(2000)
    agent = pamdp.MPDQN(my_env).learn(500)  # steps my_env through Python
"""

from gymnasium.envs.registration import register, registry

from pamdp._core import AgentFileError, CoreEnv, Error, ReplayMismatch, ResetNeeded, TrainingError
from pamdp.agents import (
    MPDQN,
    PADDPG,
    PDQN,
    QPAMDP,
    SPDQN,
    DeepAgent,
    DirectEnac,
    EnacDirect,
    FixedSarsa,
    load_agent,
    presets,
)
from pamdp.envs import (
    ENV_VARIANTS,
    HARD_MOVE_ACTUATORS,
    PAPER_DOMAINS,
    CatchPointEnv,
    DomainName,
    GoalEnv,
    HardGoalEnv,
    HardMoveEnv,
    MovingEnv,
    PamdpEnv,
    PlatformEnv,
    SlidingEnv,
    VariantName,
    env_class_name,
)
from pamdp.experiments import run_experiment
from pamdp.seeds import SEED_LIMIT
from pamdp.vector import (
    CatchPointVectorEnv,
    GoalVectorEnv,
    HardGoalVectorEnv,
    HardMoveVectorEnv,
    MovingVectorEnv,
    PamdpVectorEnv,
    PlatformVectorEnv,
    SlidingVectorEnv,
)

__all__ = [
    "ENV_IDS",
    "HARD_MOVE_ACTUATORS",
    "MPDQN",
    "PADDPG",
    "PDQN",
    "QPAMDP",
    "SEED_LIMIT",
    "SPDQN",
    "AgentFileError",
    "CatchPointEnv",
    "CatchPointVectorEnv",
    "DeepAgent",
    "DirectEnac",
    "DomainName",
    "EnacDirect",
    "Error",
    "FixedSarsa",
    "GoalEnv",
    "GoalVectorEnv",
    "HardGoalEnv",
    "HardGoalVectorEnv",
    "HardMoveEnv",
    "HardMoveVectorEnv",
    "MovingEnv",
    "MovingVectorEnv",
    "PamdpEnv",
    "PamdpVectorEnv",
    "PlatformEnv",
    "PlatformVectorEnv",
    "ReplayMismatch",
    "ResetNeeded",
    "SlidingEnv",
    "SlidingVectorEnv",
    "TrainingError",
    "VariantName",
    "load_agent",
    "presets",
    "run_experiment",
]

ENV_IDS = tuple(ENV_VARIANTS)
"""The registered environment ids."""


def _register_all() -> None:
    for env_id, (domain, variant) in ENV_VARIANTS.items():
        if env_id in registry:
            continue
        name = env_class_name(domain)
        register(
            id=env_id,
            entry_point=f"pamdp.envs:{name}Env",
            vector_entry_point=f"pamdp.vector:{name}VectorEnv",
            # The later domains have no variants.
            kwargs={"variant": variant} if domain in PAPER_DOMAINS else {},
            # The core's limit: Goal's and Hard Goal's 100th decision (also their own terminal),
            # Platform's 200; Moving's and Sliding's 201st step, Catch Point's 25th and Hard
            # Move's 30th (whatever its number of actuators), which end their episodes themselves.
            max_episode_steps=CoreEnv(domain, variant).max_episode_steps,
        )


_register_all()
