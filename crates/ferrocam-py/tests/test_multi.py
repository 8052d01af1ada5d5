"""Several axes from Python (ferrocam.otg.plan_multi): the same numbers as the Rust library
through the CLI of the same checkout (its --json and otg_axes.csv, and multi-axis batch
lines), compared exactly; the vectorised answers against the scalar ones; bad input named."""

import csv
import json
import math

import ferrocam
import numpy as np
import pytest
from ferrocam import otg

# examples/axes.toml, axis by axis; axis 2 carries a constant load of 0.05 kg·m² and
# 1 N·m, and starts holding it (1 N·m through the gear of 10).
EXAMPLE = {
    "start_position": [0.0, 0.02, 0.0],
    "start_velocity": 0.0,
    "start_torque": [0.0, 0.0, 1.0 / 10.0],
    "target_position": [0.05, -0.04, 0.03],
    "target_velocity": 0.0,
    "torque_rate": [100.0, 100.0, 50.0],
    "torque": [0.5, 0.8, 0.4],
    "speed": [2.0, 2.0, 1.5],
    "inertia": [0.1, 0.2, 0.0],
    "gear": [33.0, 33.0, 10.0],
    "speed_min": [-2.0, -1.5, -1.5],
    "loads": [None, None, ferrocam.load.constant(0.05, 1.0)],
}
H = 0.0004  # s: [axis] sample_time of examples/axes.toml


def csv_value(v: float) -> float:
    """A number as the CLI writes it to a CSV: 15 significant digits."""
    return float(f"{v:.14e}")


@pytest.mark.parametrize("sync", ["time", "phase", "none"])
def test_the_example_equals_the_cli_to_the_last_digit(cli, repo, tmp_path, sync):
    out = tmp_path / sync
    rust = cli("otg", str(repo / "examples" / "axes.toml"), "--axes", "--sync", sync,
               "--json", "--out", str(out))
    multi = otg.plan_multi(**EXAMPLE, sync=sync)
    assert rust["ok"] and multi.sync == rust["sync"] == sync
    assert multi.duration == rust["duration_s"]
    assert list(multi.axis_durations) == rust["axis_durations_s"]
    assert multi.limit_violation() == rust["max_violation"]
    assert multi.final_error() == rust["final_error"]
    assert multi.max_line_deviation() == rust["max_line_deviation"]
    assert len(multi) == multi.n_axes == 3
    # otg_axes.csv: per axis torque rate, torque, position, speed on the grid of h.
    with open(out / "otg_axes.csv", newline="") as f:
        rows = [[float(x) for x in row] for row in list(csv.reader(f))[1:]]
    s = multi.samples(H)
    assert len(rows) == len(s["time"]) == math.ceil(rust["duration_s"] / H) + 1
    assert s["position"].shape == (len(rows), 3)
    for k, row in enumerate(rows):
        assert row[0] == csv_value(s["time"][k])
        for i in range(3):
            mine = [s[key][k, i] for key in ["torque_rate", "torque", "position", "speed"]]
            assert row[1 + 4 * i : 5 + 4 * i] == [csv_value(v) for v in mine], (k, i)


def test_sampled_phase_equals_the_cli(cli, repo, tmp_path):
    rust = cli("otg", str(repo / "examples" / "axes.toml"), "--axes", "--sync", "phase",
               "--mode", "sampled", "--json", "--out", str(tmp_path))
    multi = otg.plan_multi(**EXAMPLE, sync="phase", mode="sampled", sample_time=H)
    assert multi.sample_time == H
    assert multi.duration == rust["duration_s"]
    assert round(multi.duration / H) == rust["samples"]
    assert list(multi.axis_durations) == rust["axis_durations_s"]
    assert multi.max_line_deviation() == rust["max_line_deviation"]
    assert multi.continuous_duration <= multi.duration


def axis_json(case, i):
    """Axis i of `case` as an entry of a batch line's "axes" (values of 6 decimals, which
    the JSON reader and Python parse to the same double)."""
    entry = {
        "start": {"position": case["p0"][i], "speed": case["v0"][i], "torque": case["t0"][i]},
        "target": {"position": case["pf"][i], "speed": case["vf"][i]},
        "limits": {"torque_rate": case["u"][i], "torque": case["tau"][i],
                   "speed": case["w"][i], "speed_min": -case["wmin"][i]},
        "inertia": case["j"][i],
        "gear": case["g"][i],
    }
    return entry


def random_case(rng, n):
    r = lambda lo, hi: [round(float(x), 6) for x in rng.uniform(lo, hi, n)]
    w, tau, j, g = r(0.5, 3.0), r(0.5, 5.0), r(0.05, 1.0), r(1.0, 10.0)
    return {
        "p0": r(-1, 1), "pf": r(-1, 1), "u": r(5.0, 100.0), "tau": tau, "w": w,
        "wmin": r(0.5, 3.0), "j": j, "g": g,
        # Moving starts and targets within the limits: the time synchronisation case.
        "v0": [round(0.3 * x * wi, 6) for x, wi in zip(rng.uniform(-1, 1, n), w)],
        "t0": [round(0.3 * x * ti, 6) for x, ti in zip(rng.uniform(-1, 1, n), tau)],
        "vf": [round(0.2 * x * wi, 6) for x, wi in zip(rng.uniform(-1, 1, n), w)],
    }


def test_random_batch_lines_equal_the_cli_to_the_last_digit(cli, tmp_path):
    rng = np.random.default_rng(11)
    cases, lines = [], []
    for k in range(40):
        n = int(rng.integers(1, 9))
        case = random_case(rng, n)
        sync = ["time", "none"][k % 2]
        cases.append((case, sync))
        lines.append(json.dumps({"axes": [axis_json(case, i) for i in range(n)], "sync": sync}))
    # Phase synchronisation from rest to rest (a moving start must lie on the line).
    for _ in range(10):
        n = int(rng.integers(2, 6))
        case = random_case(rng, n)
        case["v0"] = case["t0"] = case["vf"] = [0.0] * n
        cases.append((case, "phase"))
        lines.append(json.dumps({"axes": [axis_json(case, i) for i in range(n)], "sync": "phase"}))
    path = tmp_path / "moves.jsonl"
    path.write_text("\n".join(lines) + "\n")
    rust = cli("otg", "--batch", str(path))
    assert len(rust) == len(cases)
    planned = 0
    for (case, sync), r in zip(cases, rust):
        args = {"start_position": case["p0"], "start_velocity": case["v0"],
                    "start_torque": case["t0"], "target_position": case["pf"],
                    "target_velocity": case["vf"], "torque_rate": case["u"], "torque": case["tau"],
                    "speed": case["w"], "inertia": case["j"], "gear": case["g"],
                    "speed_min": [-x for x in case["wmin"]]}
        if not r["ok"]:
            with pytest.raises(ferrocam.OtgError) as e:
                otg.plan_multi(**args, sync=sync)
            assert str(e.value) in r["error"]
            continue
        planned += 1
        multi = otg.plan_multi(**args, sync=sync)
        assert multi.duration == r["duration_s"]
        assert list(multi.axis_durations) == r["axis_durations_s"]
        assert multi.final_error() == r["final_error"]
        assert multi.limit_violation() == r["max_violation"]
    assert planned >= 45


def test_at_vectorised_equals_scalar_and_every_axis_ends_on_its_target():
    multi = otg.plan_multi(**EXAMPLE)
    t = np.linspace(-0.01, multi.duration + 0.01, 257)
    many = multi.at(t)
    assert many["time"].shape == (257,) and many["position"].shape == (257, 3)
    for k in [0, 1, 100, 256]:
        one = multi.at(float(t[k]))
        assert one["time"] == t[k]
        for key in ["position", "speed", "torque", "torque_rate"]:
            assert one[key].shape == (3,)
            assert list(one[key]) == list(many[key][k])
    end = multi.at(multi.duration)
    assert np.all(np.abs(end["position"] - EXAMPLE["target_position"]) < 1e-12)
    assert np.all(np.abs(end["speed"]) < 1e-12)
    # Each axis through the one-axis plan alone: its own duration (the multi-axis planner
    # finds each axis's minimum its own way, equal to rounding).
    for i in range(3):
        alone = otg.plan(*(EXAMPLE[k] if np.isscalar(EXAMPLE[k]) else EXAMPLE[k][i] for k in [
            "start_position", "start_velocity", "start_torque", "target_position",
            "target_velocity", "torque_rate", "torque", "speed", "inertia", "gear"]),
            load=EXAMPLE["loads"][i], speed_min=EXAMPLE["speed_min"][i])
        assert math.isclose(alone.duration, multi.axis_durations[i], rel_tol=1e-12)
        phases = multi.phases(i)
        assert math.isclose(sum(p[0] for p in phases), multi.duration, rel_tol=1e-12)
    deviation = multi.line_deviation(t)
    assert deviation.shape == (257,) and deviation[100] == multi.line_deviation(float(t[100]))


def test_phase_stays_on_the_line_and_none_is_each_axis_alone():
    phase = otg.plan_multi(**EXAMPLE, sync="phase")
    assert phase.max_line_deviation() < 1e-12
    assert phase.duration >= max(phase.axis_durations)
    alone = otg.plan_multi(**EXAMPLE, sync="none")
    assert alone.duration == max(alone.axis_durations)
    assert [p for p in alone.planners] == ["constant dynamics, continuous"] * 3


def test_numbers_broadcast_to_the_axes_the_loads_give():
    heavy = ferrocam.load.constant(1.0)
    multi = otg.plan_multi(0.0, 0.0, 0.0, 1.0, 0.0, 10.0, 2.0, 1.0, loads=[None, heavy, None])
    assert multi.n_axes == 3
    # The heavy axis (J = 1 + 1 kg·m²) alone takes longest, and sets the common duration.
    assert multi.axis_durations[1] == max(multi.axis_durations) == multi.duration
    assert multi.axis_durations[0] == multi.axis_durations[2] < multi.duration
    one = otg.plan_multi(0.0, 0.0, 0.0, 1.0, 0.0, 10.0, 2.0, 1.0)
    assert one.n_axes == 1 and one.duration == multi.axis_durations[0]


def test_a_position_dependent_load_on_the_line():
    # No torque-rate limit: the time-optimal parameterisation of the straight line.
    multi = otg.plan_multi([0.0, 0.0], 0.0, 0.0, [0.05, 0.03], 0.0, None, 0.5, 2.0,
                           [0.1, 0.01], 33.0, loads=[None, ferrocam.load.reference()],
                           sync="phase")
    assert multi.max_line_deviation() < 1e-12 and multi.final_error() < 1e-9
    assert multi.duration >= max(multi.axis_durations) * (1 - 1e-9)
    with pytest.raises(ferrocam.OtgError, match="not supported"):
        otg.plan_multi([0.0, 0.0], 0.0, 0.0, [0.05, 0.03], 0.0, None, 0.5, 2.0,
                       [0.1, 0.01], 33.0, loads=[None, ferrocam.load.reference()])


GOOD = {"start_position": [0.0, 0.0, 0.0], "start_velocity": 0.0, "start_torque": 0.0,
            "target_position": [1.0, -0.5, 2.0], "target_velocity": 0.0, "torque_rate": 10.0,
            "torque": 2.0, "speed": [1.0, 2.0, 3.0]}


@pytest.mark.parametrize("name", ["start_position", "start_velocity", "target_position",
                                  "torque_rate", "torque", "speed", "inertia", "gear",
                                  "speed_min", "torque_min", "torque_rate_min"])
@pytest.mark.parametrize("bad", [
    [1.0, 2.0],                          # two axes where the others have three
    [0.5, math.nan, 0.5],                # NaN
    [0.5, 0.5, math.inf],                # infinite
    np.zeros((3, 1)),                    # 2-D
    ["a", "b", "c"],                     # strings
])
def test_bad_axis_arrays_are_named(name, bad):
    args = dict(GOOD)
    args[name] = bad
    with pytest.raises(ferrocam.ArgumentError, match=name):
        otg.plan_multi(**args)


def test_bad_counts_loads_and_options_are_named():
    with pytest.raises(ferrocam.ArgumentError, match="loads has 2 entries and start_position has 3"):
        otg.plan_multi(**GOOD, loads=[None, None])
    with pytest.raises(ferrocam.ArgumentError, match=r"loads\[1\] must be a ferrocam.Load"):
        otg.plan_multi(**GOOD, loads=[None, "heavy", None])
    with pytest.raises(ferrocam.ArgumentError, match="loads has no entries"):
        otg.plan_multi(**GOOD, loads=[])
    with pytest.raises(ferrocam.ArgumentError, match="loads must be"):
        otg.plan_multi(**GOOD, loads=3.0)
    with pytest.raises(ferrocam.ArgumentError, match="start_position has 9 values.*1 to 8"):
        otg.plan_multi(**{**GOOD, "start_position": np.zeros(9), "target_position": 1.0,
                          "speed": 1.0})
    with pytest.raises(ferrocam.ArgumentError, match="start_position has 0 values"):
        otg.plan_multi(**{**GOOD, "start_position": [], "target_position": 1.0,
                          "speed": 1.0})
    with pytest.raises(ferrocam.ArgumentError, match="sync"):
        otg.plan_multi(**GOOD, sync="fast")
    with pytest.raises(ferrocam.ArgumentError, match="sample_time"):
        otg.plan_multi(**GOOD, mode="sampled")
    with pytest.raises(ferrocam.ArgumentError, match="torque_rate_min needs torque_rate"):
        otg.plan_multi(**{**GOOD, "torque_rate": None}, torque_rate_min=-1.0, sync="phase")
    multi = otg.plan_multi(**GOOD)
    for axis in [-1, 3]:
        with pytest.raises(ferrocam.ArgumentError, match="axis must be in 0..3"):
            multi.phases(axis)
    with pytest.raises(ferrocam.ArgumentError, match="t"):
        multi.at(np.zeros((2, 2)))


def test_refused_moves_name_the_axis():
    with pytest.raises(ferrocam.OtgError, match="axis 1: speed_min must be < 0"):
        otg.plan_multi(**GOOD, speed_min=[-1.0, 0.5, -1.0])
    with pytest.raises(ferrocam.OtgError, match="axis 2: start speed"):
        otg.plan_multi(**{**GOOD, "start_velocity": [0.0, 0.0, 5.0]})
    with pytest.raises(ferrocam.OtgError, match="axis 0: start speed is 0.5, but phase"):
        otg.plan_multi(**{**GOOD, "start_velocity": [0.5, 0.0, 0.0]}, sync="phase")
    # A single Load is every axis's; a negative inertia is refused naming the axis.
    with pytest.raises(ferrocam.OtgError, match="axis 0: inertia"):
        otg.plan_multi(**GOOD, inertia=[-1.0, 1.0, 1.0], loads=ferrocam.load.constant(0.5))
