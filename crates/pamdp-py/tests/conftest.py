"""Shared helpers of the pamdp Python tests."""

import gymnasium as gym
import pytest

import pamdp

ACTION_FORMATS = ("tuple", "oneof")


@pytest.fixture(params=pamdp.ENV_IDS)
def env_id(request):
    """Each registered environment id."""
    return request.param


def make(env_id, **kwargs):
    """A registered environment, wrapped as ``gym.make`` wraps it."""
    return gym.make(env_id, disable_env_checker=True, **kwargs)
