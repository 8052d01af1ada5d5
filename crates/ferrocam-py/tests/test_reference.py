"""The reference cases: the same numbers as the Rust library (through the CLI's --json in
the same run, compared exactly) and as the published reference figures."""

import math

import ferrocam
import numpy as np
import pytest

# Reference mechanism, cheb7 forward optimum (the on-line optimization paper's §4 case as
# rebuilt for the reference slider-crank): p6, p7 to the 8 printed decimals, T_RMS and T_max
# to the 3 printed decimals.
P6, P7 = -0.00136028, +0.01042414
RMS_BEFORE, RMS_AFTER, PEAK_BEFORE, PEAK_AFTER = 21.299, 13.398, 38.099, 21.113


def test_cheb7_optimum_matches_the_published_figures():
    best = ferrocam.optimize(config=None, degree=7, direction="forward")
    p6, p7 = best.free_coefficients
    # Half a unit of the last printed digit.
    assert abs(p6 - P6) <= 5e-9 and abs(p7 - P7) <= 5e-9
    assert abs(best.rms_after - RMS_AFTER) <= 5e-4
    assert abs(best.rms_before - RMS_BEFORE) <= 5e-4
    assert abs(best.peak_before - PEAK_BEFORE) <= 5e-4
    assert abs(best.peak_after - PEAK_AFTER) <= 5e-4
    assert best.converged and best.reversal is None


@pytest.mark.parametrize("direction", ["forward", "backward"])
@pytest.mark.parametrize("degree", [7, 9])
def test_optimize_equals_the_cli_to_the_last_digit(cli, tmp_path, direction, degree):
    rust = cli("optimize", "--degree", str(degree), "--direction", direction, "--json",
               "--out", str(tmp_path))[direction]
    py = ferrocam.optimize(None, degree, direction)
    assert list(py.free_coefficients) == rust["free_coefficients"]
    assert list(py.coefficients) == rust["coefficients"]
    for key in ["rms_before", "rms_after", "peak_before", "peak_after", "iterations"]:
        assert getattr(py, key) == rust[key], key


def test_optimize_both_and_a_table_config(cli, tmp_path, repo):
    config = repo / "examples" / "table.toml"
    rust = cli("optimize", str(config), "--json", "--out", str(tmp_path))
    forward, backward = ferrocam.optimize(config, 7, "both")
    assert list(forward.free_coefficients) == rust["forward"]["free_coefficients"]
    assert list(backward.free_coefficients) == rust["backward"]["free_coefficients"]
    assert backward.rms_after == rust["backward"]["rms_after"]


def test_a_python_load_gives_the_config_result():
    # The reference mechanism as a Python slider-crank object: the same optimum.
    by_config = ferrocam.optimize()
    by_load = ferrocam.optimize(load=ferrocam.load.slider_crank())
    assert list(by_load.free_coefficients) == list(by_config.free_coefficients)


# Bäckström (2014) §4.6: J = 0.1 kg·m², G = 33, u = 100 N·m/s, τ = 0.5 N·m, ω = 2 rad/s
# from rest to rest over 1e-4, 0.03, 0.05 rad; and 1 rad with u = 2000, τ = 10, ω = 30.
# Continuous durations [s], 5 printed decimals of ms.
BACKSTROM = [
    (1e-4, 100.0, 0.5, 2.0, 4.59422e-3),
    (0.03, 100.0, 0.5, 2.0, 32.42759e-3),
    (0.05, 100.0, 0.5, 2.0, 42.12121e-3),
    (1.0, 2000.0, 10.0, 30.0, 47.42424e-3),
]


def test_backstrom_durations_published_and_cli(cli, tmp_path):
    lines = []
    for dist, u, tau, w, _ in BACKSTROM:
        lines.append(
            '{"start": {"position": 0, "velocity": 0, "torque": 0}, '
            f'"target": {{"position": {dist!r}, "velocity": 0}}, '
            f'"limits": {{"torque_rate": {u!r}, "torque": {tau!r}, "speed": {w!r}}}, '
            '"inertia": 0.1, "gear": 33, "sample_time": 0.0004, "mode": "continuous"}'
        )
    cases = tmp_path / "cases.jsonl"
    cases.write_text("\n".join(lines) + "\n")
    rust = [r["duration_s"] for r in cli("otg", "--batch", str(cases))]
    dist, u, tau, w, published = (np.array(c) for c in zip(*BACKSTROM))
    batch = ferrocam.otg.plan_batch(0.0, 0.0, 0.0, dist, 0.0, u, tau, w, 0.1, 33.0)
    single = [
        ferrocam.otg.plan(0, 0, 0, d, 0, uu, tt, ww, 0.1, 33.0).duration
        for d, uu, tt, ww in zip(dist, u, tau, w)
    ]
    assert list(batch) == rust
    assert single == rust
    # Half a unit of the 5th decimal of the published milliseconds.
    assert np.all(np.abs(batch - published) <= 5e-9)


def test_sampled_mode_gives_whole_samples():
    traj = ferrocam.otg.plan(0, 0, 0, 0.05, 0, 100, 0.5, 2, 0.1, 33, mode="sampled",
                             sample_time=0.0004)
    assert traj.sample_time == 0.0004
    # Bäckström (2014) §4.6: 106 samples of 0.4 ms for 0.05 rad.
    assert math.isclose(traj.duration, 106 * 0.0004, rel_tol=1e-12)
    assert traj.continuous_duration <= traj.duration
