"""pamdp: the parameterized-action benchmarks of Masson, Ranchod & Konidaris (AAAI 2016).

Importing the package registers four Gymnasium environments::

    import gymnasium as gym
    import pamdp

    env = gym.make("pamdp/Platform-v0", action_format="oneof", render_mode="rgb_array")

``pamdp/Goal-v0`` and ``pamdp/Platform-v0`` follow the gym ports (gym-goal, gym-platform);
``pamdp/Goal-orig-v0`` and ``pamdp/Platform-orig-v0`` the paper author's original code.
See :mod:`pamdp.envs` for the spaces.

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
from pamdp.envs import ENV_VARIANTS, DomainName, GoalEnv, PamdpEnv, PlatformEnv, VariantName
from pamdp.experiments import run_experiment
from pamdp.seeds import SEED_LIMIT
from pamdp.vector import GoalVectorEnv, PamdpVectorEnv, PlatformVectorEnv

__all__ = [
    "ENV_IDS",
    "MPDQN",
    "PADDPG",
    "PDQN",
    "QPAMDP",
    "SEED_LIMIT",
    "SPDQN",
    "AgentFileError",
    "DeepAgent",
    "DirectEnac",
    "DomainName",
    "EnacDirect",
    "Error",
    "FixedSarsa",
    "GoalEnv",
    "GoalVectorEnv",
    "PamdpEnv",
    "PamdpVectorEnv",
    "PlatformEnv",
    "PlatformVectorEnv",
    "ReplayMismatch",
    "ResetNeeded",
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
        name = domain.capitalize()
        register(
            id=env_id,
            entry_point=f"pamdp.envs:{name}Env",
            vector_entry_point=f"pamdp.vector:{name}VectorEnv",
            kwargs={"variant": variant},
            # The core's limit: Goal's 100th decision (also its own terminal), Platform's 200.
            max_episode_steps=CoreEnv(domain, variant).max_episode_steps,
        )


_register_all()
