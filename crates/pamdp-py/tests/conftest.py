"""Shared helpers of the pamdp Python tests."""

import os
import signal
import threading

import gymnasium as gym
import pytest

import pamdp


@pytest.fixture(params=pamdp.ENV_IDS)
def env_id(request):
    """Each registered environment id."""
    return request.param


def make(env_id, **kwargs):
    """A registered environment, wrapped as ``gym.make`` wraps it."""
    return gym.make(env_id, disable_env_checker=True, **kwargs)


@pytest.fixture
def sigint_after():
    """``sigint_after(delay)`` sends this process SIGINT after ``delay`` seconds, with Python's
    own handler installed for the test: a process started in the background inherits SIGINT
    ignored, and Python then installs no KeyboardInterrupt handler of its own."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timers = []

    def schedule(delay):
        timer = threading.Timer(delay, os.kill, (os.getpid(), signal.SIGINT))
        timers.append(timer)
        timer.start()

    yield schedule
    for timer in timers:
        timer.cancel()
    signal.signal(signal.SIGINT, previous)
