"""Bad input from Python, generated: wrong shapes, dtypes, NaN and mismatched lengths give
a ValueError (ArgumentError) naming the argument, never a crash."""

import math

import ferrocam
import numpy as np
import pytest
from ferrocam import otg
from hypothesis import given, settings
from hypothesis import strategies as st

BATCH = ["start_position", "start_velocity", "start_torque", "target_position",
         "target_velocity", "torque_rate", "torque", "speed", "inertia", "gear"]
GOOD = [0.0, 0.0, 0.0, 1.0, 0.0, 10.0, 1.0, 1.0, 1.0, 1.0]

BAD_VALUES = [
    np.zeros((2, 3)),                    # 2-D
    np.zeros((1, 1, 1)),                 # 3-D
    np.array([1 + 2j, 3j]),              # complex
    np.array(["a", "b"]),                # strings
    np.array([True, False]),             # booleans
    np.array([object(), object()]),      # objects
    "1.5",                               # a string
    [1.0, [2.0]],                        # ragged
    {"a": 1},                            # a dict
    np.array([1.0, math.nan]),           # NaN
    np.array([math.inf, 1.0]),           # infinite
]


@pytest.mark.parametrize("position", range(len(BATCH)))
@pytest.mark.parametrize("bad", range(len(BAD_VALUES)))
def test_every_bad_batch_argument_is_named(position, bad):
    args = list(GOOD)
    args[position] = BAD_VALUES[bad]
    with pytest.raises(ferrocam.ArgumentError, match=BATCH[position]):
        otg.plan_batch(*args)


@settings(max_examples=60, deadline=None)
@given(
    lengths=st.lists(st.integers(min_value=0, max_value=6), min_size=10, max_size=10),
    dtype=st.sampled_from([np.float64, np.float32, np.int64, np.int32, np.uint8]),
)
def test_generated_lengths_broadcast_or_are_named(lengths, dtype):
    args = [np.full(n, g, dtype=dtype) if n != 1 else g for n, g in zip(lengths, GOOD)]
    sizes = {n for n in lengths if n != 1}
    if len(sizes) > 1:
        with pytest.raises(ferrocam.ArgumentError, match="same length"):
            otg.plan_batch(*args)
        return
    d = otg.plan_batch(*args)
    assert d.dtype == np.float64 and len(d) == (sizes.pop() if sizes else 1)
    assert np.all(np.isfinite(d))


@settings(max_examples=60, deadline=None)
@given(
    shape=st.lists(st.integers(min_value=0, max_value=4), min_size=0, max_size=3),
    fill=st.sampled_from([0.5, math.nan, -math.inf]),
)
def test_generated_shapes_for_arrays_of_one_dimension(shape, fill):
    value = np.full(shape, fill)
    calls = [
        ("theta", lambda v: ferrocam.load.table(v, np.ones(5))),
        ("theta", lambda v: ferrocam.load.reference().inertia(v)),
        ("x", lambda v: ferrocam.profile.cheb5().evaluate(v)),
        ("input", lambda v: ferrocam.identify.arx_ls(v, np.ones(50), 2, 0.001)),
        ("position", lambda v: ferrocam.estimate.run(v, np.ones(3), np.ones(3))),
    ]
    for name, call in calls:
        try:
            call(value)
        except ferrocam.ArgumentError as e:
            assert name in str(e)
        except ferrocam.FerrocamError:
            pass  # a valid array the library refuses, with its own message


@pytest.mark.parametrize("bad", [np.zeros((2, 2)), np.zeros(4), np.array([[1, 2, math.nan]]),
                                 np.array([["a", "b", "c"]])])
def test_robot_points_must_be_n_by_3_finite(bad):
    with pytest.raises(ferrocam.ArgumentError, match="position"):
        ferrocam.robot.DeltaRobot().inverse_kinematics(bad)


def test_mismatched_lengths_are_named():
    with pytest.raises(ferrocam.ArgumentError, match="inertia"):
        ferrocam.load.table(np.arange(5.0), np.ones(4))
    with pytest.raises(ferrocam.ArgumentError, match="output"):
        ferrocam.identify.arx_ls(np.ones(10), np.ones(11), 1, 0.001)
    with pytest.raises(ferrocam.ArgumentError, match="estimating"):
        ferrocam.estimate.run(np.ones(3), np.ones(3), np.ones(3), [0, 2, 1])
    with pytest.raises(ferrocam.ArgumentError, match="mode"):
        otg.plan(0, 0, 0, 1, 0, 1, 1, 1, mode="fast")


def test_non_contiguous_and_integer_arrays_are_accepted():
    x = np.linspace(-1, 1, 21)
    strided = np.linspace(-1, 1, 41)[::2]
    law = ferrocam.profile.cheb5()
    assert np.array_equal(law.evaluate(strided)["position"], law.evaluate(x)["position"])
    assert np.array_equal(law.evaluate(np.array([0, 1]))["position"], law.evaluate([0.0, 1.0])["position"])
