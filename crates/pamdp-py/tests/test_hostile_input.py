"""Hostile input: whatever Python values user code passes, pamdp raises only its own errors
(``pamdp.Error`` and its subclasses), ``ValueError``, ``TypeError`` or ``FileNotFoundError`` —
never another exception, never a Rust panic (``pyo3_runtime.PanicException``), never an aborted
interpreter — and a refused call leaves the environment or agent as it was: the next valid call
gives what an untouched twin, built and seeded alike, gives.

Hypothesis draws the values, derandomized (the same examples on every run, for CI); the
regressions of the bugs it found are plain tests at the end (``test_regression_*``)."""

from __future__ import annotations

import copy
import functools
import json
import math
import os
import re
import shutil
import warnings
from decimal import Decimal
from fractions import Fraction
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import pamdp
from pamdp.envs import ACTION_FORMATS

ALLOWED = (pamdp.Error, ValueError, TypeError, FileNotFoundError)
"""The exceptions hostile input may raise."""


def fuzz(examples: int) -> settings:
    """Hypothesis settings: ``examples`` examples, the same ones on every run (CI is reproducible),
    no deadline (a slow CI machine is no failure) and no example database written."""
    return settings(
        max_examples=examples,
        deadline=None,
        derandomize=True,
        database=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much],
    )


def attempt(call: Any, *args: Any, **kwargs: Any) -> tuple[bool, Any]:
    """``(True, result)`` if ``call`` accepts the arguments, ``(False, error)`` if it refuses them
    with an allowed exception; any other exception — a ``PanicException`` is a ``BaseException``,
    a warning turned into an error is a ``Warning`` — fails the test, naming its type."""
    try:
        return True, call(*args, **kwargs)
    except ALLOWED as err:
        return False, err
    except (KeyboardInterrupt, SystemExit):
        raise
    except BaseException as err:
        kind = f"{type(err).__module__}.{type(err).__qualname__}"
        raise AssertionError(f"hostile input raised {kind}: {err}") from err


def same(a: Any, b: Any) -> bool:
    """Deep equality of step and predict results (arrays elementwise, NaN equal to NaN)."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        if a.dtype.kind in "fc" and b.dtype.kind in "fc":
            return a.shape == b.shape and bool(np.array_equal(a, b, equal_nan=True))
        return a.shape == b.shape and bool(np.array_equal(a, b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, (tuple, list)) and isinstance(b, (tuple, list)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return bool(a == b)


# Hostile values.


class Opaque:
    """An object of no numeric kind."""

    def __repr__(self) -> str:
        return "Opaque()"


class IndexLike:
    """An object that is an integer through ``__index__`` (as numpy integers are)."""

    def __init__(self, value: int) -> None:
        self.value = value

    def __index__(self) -> int:
        return self.value

    def __repr__(self) -> str:
        return f"IndexLike({self.value})"


class FloatLike:
    """An object that is a number through ``__float__``."""

    def __init__(self, value: float) -> None:
        self.value = value

    def __float__(self) -> float:
        return self.value

    def __repr__(self) -> str:
        return f"FloatLike({self.value})"


SPECIAL_FLOATS = [
    math.nan,
    -math.nan,
    math.inf,
    -math.inf,
    0.0,
    -0.0,
    5e-324,
    -5e-324,
    2.2250738585072014e-308,
    1e-300,
    1e6,
    1e6 + 1,
    -1e6 - 1,
    3.4028235e38,
    3.5e38,
    1e300,
    1e308,
    -1e308,
    1.7976931348623157e308,
]
SPECIAL_INTS = [0, 1, -1, 2, 3, 7, 2**31, 2**63 - 1, 2**63, -(2**63), -(2**63) - 1, 2**64 - 1, 2**64, 2**100, -(2**70)]
HUGE_INTS = [10**400, -(10**400)]
"""Integers that no float64 holds."""

floats = st.floats() | st.sampled_from(SPECIAL_FLOATS)
ints = st.integers(-10, 10) | st.sampled_from(SPECIAL_INTS + HUGE_INTS) | st.integers()
numpy_scalars = st.one_of(
    floats.map(np.float64),
    st.floats(width=32).map(np.float32),
    st.floats(width=16).map(np.float16),
    st.integers(-128, 127).map(np.int8),
    st.integers(0, 2**64 - 1).map(np.uint64),
    st.integers(-(2**63), 2**63 - 1).map(np.int64),
    st.booleans().map(np.bool_),
    st.complex_numbers(allow_nan=True).map(np.complex128),
    st.complex_numbers(allow_nan=True, width=64).map(np.complex64),
    st.just(np.datetime64("2020-01-01")),
    st.just(np.timedelta64(3, "s")),
    st.text(max_size=3).map(np.str_),
)
odd_objects = st.one_of(
    st.builds(Opaque),
    ints.filter(lambda i: abs(i) < 2**80).map(IndexLike),
    floats.map(FloatLike),
    st.sampled_from([Fraction(1, 3), Decimal("1.5"), Decimal("nan"), Decimal("1e999"), Decimal("-1e-999")]),
    st.sampled_from([object(), Ellipsis, NotImplemented, slice(1, 2), range(3), b"\x00\xff", bytearray(b"1")]),
    st.sampled_from([print, int, np.float64]),
)
scalars = st.one_of(
    st.none(),
    st.booleans(),
    ints,
    floats,
    st.complex_numbers(allow_nan=True, allow_infinity=True),
    st.text(max_size=4),
    st.sampled_from(["0.5", "1e400", "nan", "-inf", " 3 ", "0x10"]),
    st.binary(max_size=4),
    numpy_scalars,
    odd_objects,
)
DTYPES = [
    np.dtype(np.float64),
    np.dtype(np.float32),
    np.dtype(np.float16),
    np.dtype(">f8"),
    np.dtype(np.int8),
    np.dtype(np.int64),
    np.dtype(np.uint64),
    np.dtype(np.bool_),
    np.dtype(np.complex128),
    np.dtype("U3"),
    np.dtype("S2"),
    np.dtype("datetime64[s]"),
    np.dtype("timedelta64[ms]"),
    np.dtype([("a", "f8"), ("b", "i4")]),
]


@st.composite
def object_arrays(draw: st.DrawFn, shape: Any = None) -> np.ndarray:
    """An array of dtype object holding any scalars."""
    if shape is None:
        shape = draw(hnp.array_shapes(min_dims=0, max_dims=2, min_side=0, max_side=3))
    array = np.empty(shape, dtype=object)
    for position in np.ndindex(*array.shape):
        array[position] = draw(scalars)
    return array


def arrays(shape: Any = None, *, float_elements: bool = True) -> st.SearchStrategy[np.ndarray]:
    """numpy arrays of any dtype and (unless given) shape; float arrays hold the special values."""
    shapes = hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=4) if shape is None else st.just(shape)
    typed = hnp.arrays(dtype=st.sampled_from(DTYPES), shape=shapes)
    if float_elements:
        typed |= hnp.arrays(dtype=np.float64, shape=shapes, elements=floats)
    return typed | object_arrays(shape)


junk = st.recursive(
    scalars | arrays(),
    lambda inner: st.one_of(
        st.lists(inner, max_size=4),
        st.lists(inner, max_size=4).map(tuple),
        st.dictionaries(st.text(max_size=3) | ints, inner, max_size=3),
        st.sets(st.integers(-3, 3), max_size=3),
    ),
    max_leaves=8,
)
"""Any Python value."""


@functools.cache
def param_vectors(dim: int) -> st.SearchStrategy[Any]:
    """Parameters of an action of dimension ``dim``: of the right shape with any values, of
    the right values in other containers and dtypes, of other shapes, or anything."""
    right = hnp.arrays(np.float64, (dim,), elements=floats)
    return st.one_of(
        right,
        hnp.arrays(np.float64, (dim,), elements=st.floats(-2.0, 2.0)),
        right.map(lambda a: a.tolist()),
        right.map(lambda a: tuple(a.tolist())),
        st.lists(scalars, min_size=dim, max_size=dim),
        arrays((dim,)),
        arrays((1, dim)),
        arrays((dim + 1,)),
        arrays(),
        junk,
    )


@functools.cache
def action_indices(count: int) -> st.SearchStrategy[Any]:
    """Action indices: valid ones, out of range, and of every other kind."""
    return st.one_of(
        st.integers(0, count - 1),
        st.integers(-3, count + 2),
        st.sampled_from(SPECIAL_INTS + HUGE_INTS),
        st.integers(0, count - 1).map(np.int64),
        st.integers(0, count - 1).map(np.uint8),
        st.sampled_from([np.uint64(2**64 - 1), np.int64(-1), np.array(1), np.array([1]), np.array(1.0)]),
        st.integers(0, count - 1).map(IndexLike),
        st.integers(-3, count + 2).map(float),
        st.booleans(),
        scalars,
    )


def boxes_of(space: gym.Space[Any]) -> tuple[spaces.Box, ...]:
    """The parameter boxes of a single environment's action space, in either format."""
    return tuple(space.spaces if isinstance(space, spaces.OneOf) else space.spaces[1].spaces)


def actions_for(space: gym.Space[Any]) -> st.SearchStrategy[Any]:
    """Actions for an environment of ``space`` (either format): well-formed pairs with hostile
    values, the ``Tuple`` layout, pairs of the wrong length, and anything."""
    return _actions(tuple(box.shape[0] for box in boxes_of(space)))


@functools.cache
def _actions(dims: tuple[int, ...]) -> st.SearchStrategy[Any]:
    count = len(dims)
    # Pairs whose index (when valid) names an action of the parameters' dimension.
    pairs = st.one_of(
        *[
            st.tuples(
                st.sampled_from([a for a in range(count) if dims[a] == d]) | action_indices(count), param_vectors(d)
            )
            for d in sorted(set(dims))
        ]
    )
    per_action = st.tuples(*[hnp.arrays(np.float64, (d,), elements=floats) for d in dims])
    return st.one_of(
        pairs,
        pairs.map(list),
        st.tuples(action_indices(count), per_action),
        st.tuples(action_indices(count), st.lists(param_vectors(max(dims)), max_size=count + 1).map(tuple)),
        st.tuples(action_indices(count)),
        st.tuples(action_indices(count), param_vectors(max(dims)), junk),
        junk,
    )


def valid_action(env: gym.Env[Any, Any]) -> tuple[int, np.ndarray]:
    """A fixed action every environment takes: action 0 with its box's point nearest zero."""
    box = env.unwrapped._boxes[0]
    return 0, np.clip(np.zeros(box.shape), box.low, box.high)


# Environments, vector environments and agents, built once and reused by every example (a
# refused call must leave them as they were, which each example checks).

ENV_CASES = [(env_id, {}) for env_id in pamdp.ENV_IDS] + [("pamdp/HardMove-v0", {"n_actuators": 6})]
ENV_CASE_IDS = [f"{env_id}{kwargs or ''}" for env_id, kwargs in ENV_CASES]
_envs: dict[Any, tuple[Any, Any]] = {}


def env_pair(env_id: str, kwargs: dict[str, Any], action_format: str) -> tuple[Any, Any]:
    """An environment and its twin, made alike."""
    key = (env_id, tuple(sorted(kwargs.items())), action_format)
    if key not in _envs:
        _envs[key] = tuple(  # type: ignore[assignment]
            gym.make(env_id, disable_env_checker=True, action_format=action_format, **kwargs) for _ in range(2)
        )
    return _envs[key]


def check_twins_agree(env: Any, twin: Any, seed: int) -> None:
    """``env`` and ``twin`` hold the same state and take the same valid step alike (and, if
    that ends the episode, reset alike)."""
    assert np.array_equal(env.unwrapped.state(), twin.unwrapped.state()), "the state moved"
    action = valid_action(env)
    ours, theirs = env.step(action), twin.step(action)
    assert same(ours, theirs), f"a valid step after the hostile call differs: {ours} != {theirs}"
    if ours[2] or ours[3]:
        assert same(env.reset(seed=seed), twin.reset(seed=seed))


def check_step_result(env: Any, result: Any) -> None:
    """An accepted step returns a finite observation of the space's shape and a finite reward."""
    obs, reward, terminated, truncated, info = result
    assert obs.shape == env.observation_space.shape and obs.dtype == np.float32
    assert np.isfinite(obs).all(), f"an accepted action gave the observation {obs}"
    assert math.isfinite(reward), f"an accepted action gave the reward {reward}"
    assert isinstance(terminated, bool) and isinstance(truncated, bool)
    assert np.isfinite(info["executed_params"]).all()


@pytest.mark.parametrize(("env_id", "kwargs"), ENV_CASES, ids=ENV_CASE_IDS)
@fuzz(250)
@given(data=st.data(), action_format=st.sampled_from(ACTION_FORMATS), seed=st.integers(0, 2**64 - 1))
def test_step_with_any_action(env_id: str, kwargs: dict[str, Any], data: Any, action_format: str, seed: int) -> None:
    env, twin = env_pair(env_id, kwargs, action_format)
    env.reset(seed=seed)
    twin.reset(seed=seed)
    if data.draw(st.booleans(), label="a step first"):
        ours, theirs = env.step(valid_action(env)), twin.step(valid_action(twin))
        assert same(ours, theirs)
        if ours[2] or ours[3]:
            env.reset(seed=seed)
            twin.reset(seed=seed)
    action = data.draw(actions_for(env.action_space), label="action")
    accepted, result = attempt(env.step, action)
    if accepted:
        check_step_result(env, result)
        assert same(twin.step(action), result), "the same action stepped the twin otherwise"
        if result[2] or result[3]:
            return
    check_twins_agree(env, twin, seed)


seeds = st.one_of(
    st.none(),
    st.integers(0, 2**64 - 1),
    st.sampled_from(SPECIAL_INTS + HUGE_INTS),
    st.integers(),
    st.integers(0, 2**63 - 1).map(np.int64),
    st.integers(0, 2**64 - 1).map(np.uint64),
    st.sampled_from([np.int64(-1), np.int8(-5), np.bool_(True), np.array(3), np.float64(2.0)]),
    st.floats(),
    st.booleans(),
    st.text(max_size=4),
    junk,
)
options = st.one_of(
    st.none(),
    st.just({}),
    st.dictionaries(st.text(max_size=5), junk, min_size=1, max_size=3),
    st.dictionaries(ints, junk, min_size=1, max_size=2),
    junk,
)


@pytest.mark.parametrize(("env_id", "kwargs"), ENV_CASES, ids=ENV_CASE_IDS)
@fuzz(60)
@given(seed=seeds, options=options, start=st.integers(0, 2**64 - 1))
def test_reset_with_any_seed_and_options(
    env_id: str, kwargs: dict[str, Any], seed: Any, options: Any, start: int
) -> None:
    env, twin = env_pair(env_id, kwargs, "tuple")
    env.reset(seed=start)
    twin.reset(seed=start)
    generator = env.unwrapped.np_random.bit_generator.state
    accepted, result = attempt(env.reset, seed=seed, options=options)
    if accepted:
        assert same(twin.reset(seed=seed, options=options), result), "the same reset gave the twin another start"
    else:
        assert env.unwrapped.np_random.bit_generator.state == generator, "a refused reset reseeded np_random"
    check_twins_agree(env, twin, start)


@functools.cache
def state_changes(length: int) -> st.SearchStrategy[tuple[str, Any]]:
    """How to make a state to reset to from the current one of ``length`` values: put hostile
    values in, as an array or a list; add or drop a value; or anything else instead."""
    puts = st.lists(st.tuples(st.integers(0, length - 1), floats), min_size=1, max_size=3)
    return st.one_of(
        st.tuples(st.sampled_from(["array", "list"]), puts),
        st.tuples(st.sampled_from(["longer", "shorter"]), st.none()),
        st.tuples(st.just("instead"), arrays((length,)) | junk),
    )


def changed_state(state: np.ndarray, change: tuple[str, Any]) -> Any:
    kind, what = change
    if kind in ("array", "list"):
        mutated = state.copy()
        for i, value in what:
            mutated[i] = value
        return mutated if kind == "array" else mutated.tolist()
    if kind == "longer":
        return [*state.tolist(), 0.0]
    if kind == "shorter":
        return state[:-1]
    return what


noises = st.none() | st.lists(st.lists(floats, max_size=3), max_size=3) | junk


@pytest.mark.parametrize(("env_id", "kwargs"), ENV_CASES, ids=ENV_CASE_IDS)
@fuzz(100)
@given(data=st.data(), start=st.integers(0, 2**64 - 1))
def test_reset_to_any_state(env_id: str, kwargs: dict[str, Any], data: Any, start: int) -> None:
    env, twin = env_pair(env_id, kwargs, "tuple")
    env.reset(seed=start)
    twin.reset(seed=start)
    state = changed_state(env.unwrapped.state(), data.draw(state_changes(len(env.unwrapped.state())), label="state"))
    noise = data.draw(noises, label="noise")
    accepted, result = attempt(env.unwrapped.reset_to_state, state, noise)
    if accepted:
        assert np.isfinite(result[0]).all(), f"an accepted state gave the observation {result[0]}"
        assert same(twin.unwrapped.reset_to_state(state, noise), result)
        # A replay's noise may not fit a step: that is a ReplayMismatch, an allowed pamdp.Error.
        ours, theirs = attempt(env.step, valid_action(env)), attempt(twin.step, valid_action(twin))
        assert ours[0] == theirs[0] and (not ours[0] or same(ours[1], theirs[1]))
        env.reset(seed=start)
        twin.reset(seed=start)
    check_twins_agree(env, twin, start)


# Vector environments.

VECTOR_CASES = [
    "pamdp/Goal-v0",
    "pamdp/Platform-orig-v0",
    "pamdp/Moving-v0",
    "pamdp/CatchPoint-v0",
    "pamdp/HardMove-v0",
]
_vectors: dict[Any, tuple[Any, Any]] = {}


def vector_pair(env_id: str, n: int, action_format: str) -> tuple[Any, Any]:
    key = (env_id, n, action_format)
    if key not in _vectors:
        _vectors[key] = tuple(  # type: ignore[assignment]
            gym.make_vec(env_id, num_envs=n, action_format=action_format) for _ in range(2)
        )
    return _vectors[key]


def valid_batch(vec: Any) -> tuple[np.ndarray, np.ndarray]:
    """Action 0 with parameters zero clipped into its box, for every copy (the compact layout)."""
    boxes = boxes_of(vec.single_action_space)
    row = np.zeros(max(b.shape[0] for b in boxes))
    row[: boxes[0].shape[0]] = np.clip(np.zeros(boxes[0].shape), boxes[0].low, boxes[0].high)
    return np.zeros(vec.num_envs, dtype=np.int64), np.tile(row, (vec.num_envs, 1))


def batches_for(vec: Any) -> st.SearchStrategy[Any]:
    """Batches of actions for ``vec``: every layout with a wrong size or hostile values, or anything."""
    return _batches(vec.num_envs, tuple(b.shape[0] for b in boxes_of(vec.single_action_space)))


@functools.cache
def _batches(n: int, dims: tuple[int, ...]) -> st.SearchStrategy[Any]:
    count, width = len(dims), max(dims)
    sizes = sorted({0, n - 1, n, n + 1})

    def indices(m: int) -> st.SearchStrategy[Any]:
        return st.one_of(
            hnp.arrays(np.int64, (m,), elements=st.integers(0, count - 1)),
            hnp.arrays(np.int64, (m,), elements=st.integers(0, count - 1)),
            hnp.arrays(np.int64, (m,), elements=st.integers(-(2**63), 2**63 - 1)),
            hnp.arrays(np.uint64, (m,)),
            hnp.arrays(st.sampled_from(DTYPES), (m,)),
            hnp.arrays(np.int64, (m, 1), elements=st.integers(0, count - 1)),
            st.lists(action_indices(count), min_size=m, max_size=m),
        )

    def compact(rows: int) -> st.SearchStrategy[Any]:
        return st.one_of(
            hnp.arrays(np.float64, (rows, width), elements=floats),
            hnp.arrays(np.float64, (rows, width), elements=st.floats(-2.0, 2.0)),
            arrays((rows, width)),
            arrays((rows, width + 1)),
            hnp.arrays(np.float64, (rows, width), elements=floats).map(lambda a: a.tolist()),
            st.lists(st.lists(floats, max_size=width + 1), min_size=rows, max_size=rows),  # ragged rows
        )

    def per_action(rows: int) -> st.SearchStrategy[Any]:
        arrays_ = [hnp.arrays(np.float64, (rows, d), elements=floats) | arrays((rows, d)) for d in dims]
        return st.tuples(*arrays_) | st.lists(arrays_[0], max_size=count + 1).map(tuple)

    pairs = [st.lists(st.tuples(action_indices(count), param_vectors(width)), min_size=m, max_size=m) for m in sizes]
    return st.one_of(
        *[st.tuples(indices(m), compact(rows)) for m in (n, *sizes) for rows in sorted({n, m, n + 1})],
        *[st.tuples(indices(m), per_action(rows) | junk) for m in (n, *sizes) for rows in sorted({n, m})],
        *pairs,
        junk,
    )


@pytest.mark.parametrize("env_id", VECTOR_CASES)
@fuzz(200)
@given(data=st.data(), n=st.integers(1, 3), action_format=st.sampled_from(ACTION_FORMATS), seed=st.integers(0, 2**60))
def test_vector_step_with_any_batch(env_id: str, data: Any, n: int, action_format: str, seed: int) -> None:
    vec, twin = vector_pair(env_id, n, action_format)
    assert same(vec.reset(seed=seed), twin.reset(seed=seed))
    batch = data.draw(batches_for(vec), label="batch")
    accepted, result = attempt(vec.step, batch)
    if accepted:
        assert np.isfinite(result[0]).all() and np.isfinite(result[1]).all()
        assert same(twin.step(batch), result), "the same batch stepped the twin otherwise"
    ours, theirs = vec.step(valid_batch(vec)), twin.step(valid_batch(twin))
    assert same(ours, theirs), "a valid step after the hostile batch differs"


@pytest.mark.parametrize("env_id", VECTOR_CASES[:2])
@fuzz(100)
@given(seed=seeds | st.lists(seeds, min_size=0, max_size=4), options=options, n=st.integers(1, 3))
def test_vector_reset_with_any_seed(env_id: str, seed: Any, options: Any, n: int) -> None:
    vec, twin = vector_pair(env_id, n, "tuple")
    vec.reset(seed=5)
    twin.reset(seed=5)
    accepted, result = attempt(vec.reset, seed=seed, options=options)
    if accepted and seed is not None:
        assert same(twin.reset(seed=seed, options=options), result)
    elif accepted:
        twin.reset(seed=seed, options=options)
    if not accepted:
        ours, theirs = vec.reset(), twin.reset()
        assert same(ours, theirs), "a refused reset moved the copies' streams"


# Agents.


class Reach(gym.Env[np.ndarray, Any]):
    """A small environment of the user's own: two actions, each moving by its parameter."""

    def __init__(self) -> None:
        self.observation_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
        box = spaces.Box(0.0, 1.0, (1,), np.float32)
        self.action_space = spaces.Tuple((spaces.Discrete(2), spaces.Tuple((box, box))))
        self.x = 0.0
        self.t = 0

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        self.x, self.t = float(self.np_random.uniform(-1, 1)), 0
        return np.array([self.x, 0.5], np.float32), {}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict]:
        k = int(action[0])
        d = float(action[1][k][0])
        self.x = float(np.clip(self.x + (d if k == 0 else -d), -1.0, 1.0))
        self.t += 1
        done = abs(self.x - 0.5) < 0.1
        return np.array([self.x, 0.5], np.float32), 1.0 if done else -0.1, done, self.t >= 10, {}


SMALL_DEEP = {"algorithm": {"replay_memory_size": 64, "layers": [8]}}
AGENT_MAKERS = {
    "qpamdp": lambda: pamdp.QPAMDP("pamdp/Goal-orig-v0", seed=3),
    "fixed-sarsa": lambda: pamdp.FixedSarsa("pamdp/Platform-orig-v0", seed=3),
    "direct-enac": lambda: pamdp.DirectEnac("pamdp/Goal-orig-v0", seed=3),
    "qpamdp-gym-port": lambda: pamdp.QPAMDP("pamdp/Platform-v0", seed=3),
    "mpdqn": lambda: pamdp.MPDQN("pamdp/Platform-v0", seed=3, **SMALL_DEEP),
    "pdqn": lambda: pamdp.PDQN("pamdp/CatchPoint-v0", seed=3, **SMALL_DEEP),
    "spdqn": lambda: pamdp.SPDQN("pamdp/Goal-v0", seed=3, **SMALL_DEEP),
    "paddpg": lambda: pamdp.PADDPG("pamdp/HardMove-v0", seed=3, **SMALL_DEEP),
    "mpdqn-own-env": lambda: pamdp.MPDQN(Reach(), seed=3, **SMALL_DEEP),
}
_agents: dict[str, tuple[Any, Any]] = {}
FINE_OBSERVATIONS = {
    name: Reach().reset(seed=0)[0]
    if name.endswith("own-env")
    else gym.make(AGENT_MAKERS[name]().env_id, disable_env_checker=True).reset(seed=0)[0]
    for name in AGENT_MAKERS
}
"""An observation of each agent's environment (zeros are none for Goal: its policy's features
divide by distances that are then zero)."""


def agent_pair(name: str) -> tuple[Any, Any]:
    if name not in _agents:
        _agents[name] = (AGENT_MAKERS[name](), AGENT_MAKERS[name]())
    return _agents[name]


def check_action(agent: Any, action: Any, observation: Any) -> None:
    """An accepted prediction: a valid index and finite parameters of its length (one
    observation), or ``(n,)`` indices and ``(n, max_dim)`` finite parameters (a batch)."""
    core = agent.core
    if np.ndim(observation) == 2:
        indices, params = action
        n = np.shape(observation)[0]
        assert indices.shape == (n,) and params.shape == (n, max(core.param_dims))
        assert ((indices >= 0) & (indices < core.num_actions)).all()
        assert np.isfinite(params).all(), f"predict gave the parameters {params}"
        return
    index = int(action[0])
    assert 0 <= index < core.num_actions
    params = np.asarray(action[1][index] if isinstance(action[1], tuple) else action[1], dtype=np.float64)
    assert np.isfinite(params).all(), f"predict gave the parameters {params}"


@functools.cache
def observations_for(dim: int) -> st.SearchStrategy[Any]:
    """Observations: of the right shape with hostile values, batches, other shapes, or anything."""
    batches = [
        strategy
        for n in range(4)
        for strategy in (
            hnp.arrays(np.float64, (n, dim), elements=floats),
            hnp.arrays(np.float32, (n, dim), elements=st.floats(-1.0, 1.0, width=32)),
            arrays((n, dim)),
        )
    ]
    return st.one_of(
        hnp.arrays(np.float64, (dim,), elements=floats),
        hnp.arrays(np.float64, (dim,), elements=st.floats(-1.0, 1.0)),
        *batches,
        hnp.arrays(np.float64, (dim,), elements=floats).map(lambda a: a.tolist()),
        st.lists(scalars, min_size=dim, max_size=dim),
        arrays((dim,)),
        arrays((dim + 1,)),
        arrays((1, 1, dim)),
        arrays(),
        junk,
    )


@pytest.mark.parametrize("name", list(AGENT_MAKERS))
@fuzz(200)
@given(data=st.data(), deterministic=st.sampled_from([True, False, 1, 0, None, "yes", np.bool_(False)]))
def test_predict_with_any_observation(name: str, data: Any, deterministic: Any) -> None:
    agent, twin = agent_pair(name)
    observation = data.draw(observations_for(agent.core.observation_dim), label="observation")
    accepted, action = attempt(agent.predict, observation, deterministic)
    if accepted:
        check_action(agent, action[0], observation)
        assert same(twin.predict(observation, deterministic), action), "the twin predicted otherwise"
    elif "not a finite number" in str(action):
        # The policy's output overflowed: refused once the action was drawn, so the twin draws it too.
        with pytest.raises(ValueError) as err:
            twin.predict(observation, deterministic)
        assert str(err.value) == str(action)
    fine = FINE_OBSERVATIONS[name]
    assert same(agent.predict(fine, deterministic=False), twin.predict(fine, deterministic=False)), (
        "a refused prediction moved the sampling stream"
    )


# Agent files.

LOADABLE = ["qpamdp", "fixed-sarsa", "direct-enac", "mpdqn", "pdqn", "paddpg"]


@pytest.fixture(scope="module")
def agent_files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[Path, bytes, Any]]:
    """One saved file of each loadable agent: its path, bytes and JSON."""
    root = tmp_path_factory.mktemp("agents")
    for name in LOADABLE:
        path = root / f"{name}.json"
        AGENT_MAKERS[name]().save(path)
        _agent_files[name] = (path, path.read_bytes(), json.loads(path.read_text()))
    return _agent_files


_agent_files: dict[str, tuple[Path, bytes, Any]] = {}


def leaf_paths(value: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """The paths of every value in a JSON document (long number lists count as one value and
    their first and last entries)."""
    paths = [prefix] if prefix else []
    if isinstance(value, dict):
        for key, item in value.items():
            paths += leaf_paths(item, (*prefix, key))
    elif isinstance(value, list):
        if len(value) > 4 and all(isinstance(v, (int, float)) for v in value):
            paths += [(*prefix, 0), (*prefix, len(value) - 1)]
        else:
            for i, item in enumerate(value):
                paths += leaf_paths(item, (*prefix, i))
    return paths


json_junk = st.recursive(
    st.none()
    | st.booleans()
    | st.integers()
    | st.sampled_from([*SPECIAL_INTS, 10**30, -(10**30), 2**64 + 1])
    | st.floats(allow_nan=False, allow_infinity=False)
    | st.sampled_from([1e308, -1e308, 5e-324, -0.0])
    | st.text(max_size=6),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=4), inner, max_size=3),
    max_leaves=5,
)


NEW_NUMBERS = ["1e999", "-1e400", "NaN", "Infinity", "18446744073709551616", "-0", "1e-400", "1.5"]
"""Numbers JSON cannot hold, or that serde reads specially, to put in an agent file's text."""


def mutate(document: Any, mutations: list[tuple[tuple[Any, ...], str, Any, str]]) -> bytes:
    """``document`` with each ``(path, how, value, key)`` applied: the value at ``path``
    replaced by ``value`` or deleted, or ``value`` added under the new ``key`` beside it (the
    containers on the path are copied, the document is left alone)."""
    for path, how, value, key in mutations:
        document = changed(document, path, how, value, key)
    return json.dumps(document).encode()


def changed(node: Any, path: tuple[Any, ...], how: str, value: Any, key: str) -> Any:
    """A copy of ``node`` with one mutation of :func:`mutate` at ``path`` (``node`` itself if
    the path no longer exists)."""
    copied = copy.copy(node)
    try:
        if len(path) > 1:
            copied[path[0]] = changed(node[path[0]], path[1:], how, value, key)
        elif how == "replace":
            copied[path[0]] = value
        elif how == "delete":
            del copied[path[0]]
        elif isinstance(copied, dict):
            copied[key] = value
    except (KeyError, IndexError, TypeError):
        return node  # an earlier mutation removed the path
    return copied


def renumber(text: str, at: int, new: str) -> bytes:
    """``text`` with the number starting at ``at`` replaced by ``new``."""
    end = at
    while end < len(text) and (text[end].isdigit() or text[end] in ".e-+"):
        end += 1
    return (text[:at] + new + text[end:]).encode()


@functools.cache
def hostile_files(name: str) -> st.SearchStrategy[bytes]:
    """Hostile variants of agent ``name``'s saved file: random bytes, the file cut short, its
    JSON with values replaced, deleted or added, or its text with a number no JSON holds."""
    _, raw, document = _agent_files[name]
    text = raw.decode()
    numbers = [m.start() for m in re.finditer(r"(?<![\d.eE+-])\d", text)]
    mutation = st.tuples(
        st.sampled_from(leaf_paths(document)),
        st.sampled_from(["replace", "replace", "delete", "add"]),
        json_junk,
        st.text(max_size=5),
    )
    return st.one_of(
        st.binary(max_size=300),
        st.sampled_from([b"", b"{}", b"null", b"[]", b"\xff\xfe", b"\x00", b'{"format": "pamdp-agent"}']),
        st.integers(0, len(raw) - 1).map(lambda k: raw[:k]),
        st.lists(mutation, min_size=1, max_size=3).map(lambda ms: mutate(document, ms)),
        st.lists(mutation, min_size=1, max_size=3).map(lambda ms: mutate(document, ms)),
        st.tuples(st.sampled_from(numbers), st.sampled_from(NEW_NUMBERS)).map(lambda t: renumber(text, *t)),
    )


@fuzz(500)
@given(data=st.data(), loader=st.sampled_from(["load_agent", "class", "seeded"]))
def test_load_any_file(agent_files: dict[str, tuple[Path, bytes, Any]], data: Any, loader: str) -> None:
    name = data.draw(st.sampled_from(LOADABLE), label="agent")
    raw = data.draw(hostile_files(name), label="file")
    path = agent_files[name][0].with_name("hostile.json")
    path.write_bytes(raw)
    replay = agent_files[name][0].with_suffix(".replay")
    if replay.exists():
        shutil.copy(replay, path.with_suffix(".replay"))
    if loader == "load_agent":
        accepted, agent = attempt(pamdp.load_agent, path)
    elif loader == "class":
        accepted, agent = attempt(type(agent_pair(name)[0]).load, path)
    else:
        accepted, agent = attempt(pamdp.load_agent, path, seed=data.draw(seeds, label="seed"))
    if not accepted:
        return
    # A file that loads gives an agent that works (or refuses with an allowed error).
    dim = agent.core.observation_dim
    for observation in (np.zeros(dim), np.full((2, dim), 0.5)):
        for deterministic in (True, False):
            ok, action = attempt(agent.predict, observation, deterministic)
            if ok:
                check_action(agent, action[0], observation)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # a run shorter than the schedule's first update
        attempt(agent.evaluate, 1)
        attempt(agent.learn, 1)


@fuzz(100)
@given(
    name=st.text(max_size=12) | st.sampled_from(["a\x00b", "\x00", "nul\x00.json", "\udcff", "é.json", " ", ".."]),
    nested=st.booleans(),
    seed=st.none() | st.integers(0, 2**64 - 1),
    as_bytes=st.booleans(),
)
def test_load_a_path_that_does_not_exist(
    tmp_path_factory: Any, name: str, nested: bool, seed: int | None, as_bytes: bool
) -> None:
    root = tmp_path_factory.getbasetemp() / "no-such-dir"
    if name in ("", ".", "..") or "/" in name:
        name = f"x{name.replace('/', '_')}.json"
    path: Any = str(root / "deeper" / name) if nested else str(root / name)
    if as_bytes:
        path = os.fsencode(path)
    for load in (pamdp.load_agent, pamdp.QPAMDP.load, pamdp.MPDQN.load):
        accepted, _ = attempt(load, path, seed=seed)
        assert not accepted, f"{path!r} loaded"


@fuzz(100)
@given(path=junk)
def test_load_with_any_path_value(path: Any) -> None:
    if isinstance(path, (str, bytes)):
        return  # strings are paths: test_load_a_path_that_does_not_exist
    accepted, _ = attempt(pamdp.load_agent, path)
    assert not accepted


# Keyword arguments of the constructors and calls that take numbers.

counts = st.one_of(
    st.sampled_from([-1, -(2**70), 2**64, 2**100, 10**400, np.int64(-1), np.int8(-3), np.bool_(True)]),
    st.integers(max_value=-1),
    st.integers(min_value=2**64),
    st.floats(),
    st.booleans(),
    st.text(max_size=3),
    st.none(),
    numpy_scalars.filter(lambda v: not isinstance(v, np.integer)),
    junk.filter(lambda v: not isinstance(v, (int, np.integer))),
)
"""Counts no call can take (a valid one would train or allocate for real)."""


@fuzz(300)
@given(
    call=st.sampled_from(["make", "make-hard-move", "make-vec", "learn", "evaluate", "render", "experiment"]),
    value=counts,
    data=st.data(),
)
def test_counts_and_sizes_of_any_value(tmp_path_factory: Any, call: str, value: Any, data: Any) -> None:
    out = tmp_path_factory.getbasetemp() / "counts"
    if call == "make":
        # pamdp's classes (gym.make checks render_mode itself, with warnings of its own).
        key = data.draw(st.sampled_from(["n_actuators", "action_format", "render_mode", "variant"]))
        attempt(pamdp.GoalEnv, **{key: value})
    elif call == "make-hard-move":
        attempt(gym.make, "pamdp/HardMove-v0", disable_env_checker=True, n_actuators=value)
    elif call == "make-vec":
        key = data.draw(st.sampled_from(["num_envs", "num_threads", "max_episode_steps", "n_actuators"]))
        if key == "max_episode_steps" and value is None:
            return  # valid: no limit
        attempt(pamdp.HardMoveVectorEnv, **{"num_envs": 2, key: value})
    elif call == "learn":
        agent, _ = agent_pair("fixed-sarsa")
        ok, _ = attempt(agent.learn, value)
        assert not ok
    elif call == "evaluate":
        agent, _ = agent_pair("fixed-sarsa")
        ok, _ = attempt(agent.evaluate, value)
        assert not ok
    elif call == "render":
        agent, _ = agent_pair("fixed-sarsa")
        size = data.draw(st.sampled_from([value, (value, 100), (100, value), [value, value, value]]))
        if size is None:
            return  # valid: the default size
        ok, _ = attempt(agent.render_episode, out / "render", size=size)
        assert not ok
    else:
        key = data.draw(st.sampled_from(["runs", "episodes", "seed", "jobs"]))
        if value is None:
            return  # valid: the config's own
        config = {"name": "counts", "preset": "goal-fixed-sarsa-orig", "runs": 1, "episodes": 20}
        ok, _ = attempt(pamdp.run_experiment, config, out / "experiment", force=True, **{key: value})
        assert not ok


# Regressions: the bugs the fuzzing above found, each as a plain test.


@pytest.fixture
def goal() -> Any:
    env = gym.make("pamdp/Goal-v0", disable_env_checker=True)
    env.reset(seed=0)
    return env


@pytest.fixture
def goal_vec() -> Any:
    vec = gym.make_vec("pamdp/Goal-v0", num_envs=2)
    vec.reset(seed=0)
    return vec


def test_regression_an_action_index_beyond_64_bits_is_an_unknown_action(goal: Any) -> None:
    # Was OverflowError ("Python int too large to convert to C long").
    for index in (2**100, -(2**70), np.uint64(2**64 - 1), IndexLike(2**80)):
        with pytest.raises(ValueError, match="unknown action index"):
            goal.step((index, [0.5]))


def test_regression_vector_indices_beyond_64_bits_are_unknown_actions(goal_vec: Any) -> None:
    # Was OverflowError for a Python int, and a uint64 index wrapped round to -1.
    with pytest.raises(ValueError, match="environment 1: unknown action index 1267650600228229401496703205376"):
        goal_vec.step(([0, 2**100], np.zeros((2, 2))))
    with pytest.raises(ValueError, match="environment 1: unknown action index 18446744073709551615"):
        goal_vec.step((np.array([0, 2**64 - 1], dtype=np.uint64), np.zeros((2, 2))))


def test_regression_vector_indices_must_be_one_dimensional(goal_vec: Any) -> None:
    # A (2, 1) or (1, 2) array of indices was flattened and taken as the two copies' indices.
    for indices in (np.zeros((2, 1), np.int64), np.zeros((1, 2), np.int64)):
        with pytest.raises(ValueError, match="1-D"):
            goal_vec.step((indices, np.zeros((2, 2))))


def test_regression_complex_parameters_and_observations_are_refused(goal: Any, goal_vec: Any) -> None:
    # numpy dropped the imaginary part with a ComplexWarning (an error under -W error).
    for params in (np.array([1 + 2j]), [np.complex128(1j)], np.array([np.complex64(1j)], dtype=object)):
        with pytest.raises(TypeError, match="must be numbers"):
            goal.step((1, params))
    with pytest.raises(TypeError, match="complex"):
        goal_vec.step((np.array([1, 1]), np.zeros((2, 2), complex)))
    agent = pamdp.FixedSarsa("pamdp/Goal-orig-v0")
    with pytest.raises(TypeError, match="complex"):
        agent.predict(np.zeros(14, complex))
    with pytest.raises(TypeError, match="complex"):
        goal.unwrapped.reset_to_state(goal.unwrapped.state().astype(complex))


def test_regression_records_and_dates_are_not_numbers(goal: Any) -> None:
    # A structured array was read as its first field, dates as their day numbers.
    for params in (np.zeros(1, dtype=[("a", "f8")]), np.array(["2020-01-01"], dtype="datetime64[D]")):
        with pytest.raises(TypeError, match="must be numbers"):
            goal.step((1, params))


def test_regression_an_integer_too_large_for_a_float_is_a_value_error(goal: Any, goal_vec: Any) -> None:
    # Was OverflowError ("int too large to convert to float") from numpy.
    with pytest.raises(ValueError, match="too large for a float64"):
        goal.step((1, [10**400]))
    with pytest.raises(ValueError, match="too large for a float64"):
        goal_vec.step((np.array([1, 1]), [[10**400, 0.0], [0.0, 0.0]]))
    with pytest.raises(ValueError, match="too large for a float64"):
        pamdp.FixedSarsa("pamdp/Goal-orig-v0").predict([10**400] * 14)
    with pytest.raises(ValueError, match="too large for a float64"):
        goal.unwrapped.reset_to_state([10**400] * 14)


def test_regression_predict_refuses_to_return_non_finite_parameters() -> None:
    # An observation far outside the environment's range (finite, so accepted) gave NaN
    # parameters, which no environment takes.
    for name in ("qpamdp", "mpdqn"):
        agent, fine = AGENT_MAKERS[name](), FINE_OBSERVATIONS[name]
        with pytest.raises(ValueError, match="not a finite number"):
            agent.predict(np.full(fine.shape, 1e308))
        with pytest.raises(ValueError, match=r"observation row 1: .*not a finite number"):
            agent.predict(np.stack([fine, np.full(fine.shape, 1e308)]))


def test_regression_an_agent_file_that_is_not_utf8_is_an_agent_file_error(tmp_path: Path) -> None:
    # Was OSError ("stream did not contain valid UTF-8").
    path = tmp_path / "agent.json"
    path.write_bytes(b"\xff\xfe\x00{")
    with pytest.raises(pamdp.AgentFileError, match="not a valid pamdp agent file"):
        pamdp.load_agent(path)
    with pytest.raises(pamdp.AgentFileError, match="not a valid pamdp agent file"):
        pamdp.MPDQN.load(path, env=Reach())


def test_regression_a_path_with_a_nul_byte_is_a_value_error(tmp_path: Path) -> None:
    # Was OSError ("file name contained an unexpected NUL byte"); Python's open says ValueError.
    with pytest.raises(ValueError, match="null byte"):
        pamdp.load_agent(str(tmp_path / "a\x00b.json"))
    with pytest.raises(ValueError, match="null byte"):
        pamdp.FixedSarsa("pamdp/Goal-orig-v0").save(str(tmp_path / "a\x00b.json"))


def test_regression_a_refused_reset_leaves_np_random_alone(goal: Any) -> None:
    # reset(seed=…, options=…) reseeded env.np_random before refusing the options.
    state = goal.unwrapped.np_random.bit_generator.state
    with pytest.raises(ValueError, match="options"):
        goal.reset(seed=123, options={"x": 1})
    assert goal.unwrapped.np_random.bit_generator.state == state


def test_regression_a_refused_vector_reset_does_not_count_as_the_first_seeding() -> None:
    # A refused reset(seed=[…]) marked the copies seeded, so the next reset() did not draw
    # random seeds but continued the copies' fixed construction streams.
    def unseeded_first_obs() -> np.ndarray:
        vec = pamdp.GoalVectorEnv(num_envs=2)
        with pytest.raises(TypeError, match=r"seed\[1\]"):
            vec.reset(seed=[0, "x"])
        return vec.reset()[0]

    construction = pamdp._core.CoreVecEnv("goal", "gym-port", 2).reset([None, None])
    assert not np.array_equal(unseeded_first_obs(), construction)


def test_regression_counts_beyond_64_bits_are_value_errors(tmp_path: Path) -> None:
    # Were OverflowError from the core's integer arguments.
    agent = pamdp.FixedSarsa("pamdp/Goal-orig-v0")
    calls = [
        lambda: gym.make("pamdp/HardMove-v0", n_actuators=2**100),
        lambda: gym.make_vec("pamdp/Goal-v0", num_envs=2**64),
        lambda: gym.make_vec("pamdp/Goal-v0", num_envs=2, max_episode_steps=2**40),
        lambda: gym.make_vec("pamdp/Goal-v0", num_envs=2, max_episode_steps=-1),
        lambda: agent.learn(2**64),
        lambda: agent.evaluate(2**70),
        lambda: agent.render_episode(tmp_path, size=(2**40, 100)),
        lambda: pamdp.run_experiment({"name": "x", "preset": "goal-fixed-sarsa-orig"}, tmp_path / "x", episodes=-1),
        lambda: pamdp.run_experiment({"name": "x", "preset": "goal-fixed-sarsa-orig"}, tmp_path / "x", seed=2**64),
    ]
    for call in calls:
        with pytest.raises(ValueError):
            call()


def test_regression_too_many_vector_copies_is_a_value_error() -> None:
    # Allocating 10**15 copies aborted the interpreter ("memory allocation … failed").
    with pytest.raises(ValueError, match="cannot allocate"):
        gym.make_vec("pamdp/Goal-v0", num_envs=10**15)


def test_regression_a_numpy_integer_seeds_a_vector_env() -> None:
    # gymnasium.error.Error ("Seed must be a python integer"): the numpy seed went on to
    # Gymnasium's own seeding.
    vec, twin = gym.make_vec("pamdp/Goal-v0", num_envs=2), gym.make_vec("pamdp/Goal-v0", num_envs=2)
    np.testing.assert_array_equal(vec.reset(seed=np.int64(7))[0], twin.reset(seed=7)[0])
    np.testing.assert_array_equal(vec.reset(seed=np.uint64(2**64 - 2))[0], twin.reset(seed=2**64 - 2)[0])


def test_regression_a_numpy_timedelta_is_no_integer(goal: Any) -> None:
    # numpy counts timedelta64 among its integers: reset(seed=timedelta64(3, "s")) raised
    # OverflowError comparing it with 2**64.
    with pytest.raises(TypeError, match="seed must be an integer"):
        goal.reset(seed=np.timedelta64(3, "s"))
    with pytest.raises(TypeError, match="must be an integer"):
        pamdp.FixedSarsa("pamdp/Goal-orig-v0").learn(np.timedelta64(3, "s"))
    with pytest.raises(ValueError, match="num_envs"):
        pamdp.GoalVectorEnv(num_envs=np.timedelta64(2, "s"))


def test_regression_a_refused_batch_draws_nothing_from_the_sampling_stream() -> None:
    # A batch whose second row was not finite was refused after the first row's sampled action
    # had been drawn, so the sampling stream had moved on.
    agent, twin = AGENT_MAKERS["pdqn"](), AGENT_MAKERS["pdqn"]()
    fine = FINE_OBSERVATIONS["pdqn"]
    with pytest.raises(ValueError, match="observation row 1"):
        agent.predict(np.stack([fine, np.full(fine.shape, np.nan)]), deterministic=False)
    assert same(agent.predict(fine, deterministic=False), twin.predict(fine, deterministic=False))
