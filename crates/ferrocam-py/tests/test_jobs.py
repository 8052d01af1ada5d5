"""The simulator, the estimator and the on-line experiment against the CLI of the same
checkout, compared exactly (the CSV the CLI writes holds shortest round-trip floats)."""

import csv
import sys

import ferrocam
import numpy as np
import pytest


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], np.array(rows[1:], dtype=float)
    return {name: body[:, i] for i, name in enumerate(header)}


def csv_rounded(values):
    """The values as the CLI writes them to a CSV: 15 significant digits."""
    return np.array([float(f"{v:.14e}") for v in values])


def test_simulated_trace_equals_the_cli_trace(cli, tmp_path):
    rust = cli("simulate", "--estimate", "--out", str(tmp_path), "--json")
    py = ferrocam.sim.simulate(estimate=True)
    csv_trace = read_csv(tmp_path / "trace.csv")
    assert list(py) == list(csv_trace)
    for name, column in csv_trace.items():
        # trace.csv rounds to 15 significant digits (what a decimal keeps through a float).
        assert np.array_equal(csv_rounded(py[name]), column), name
    assert len(py["t_s"]) == rust["samples"]
    for mine, theirs in zip(py.movements, rust["movements"]):
        assert mine["rms_torque"] == theirs["rms_torque"]
        assert mine["max_torque"] == theirs["max_torque"]


def test_estimator_epsilon_equals_the_cli(cli, tmp_path):
    cli("simulate", "--estimate", "--out", str(tmp_path), "--json")
    rust = cli("estimate", str(tmp_path / "trace.csv"), "--json", "--out", str(tmp_path))
    # The same input as the CLI's: the trace it wrote.
    trace = read_csv(tmp_path / "trace.csv")
    run = ferrocam.estimate.run(trace["theta_rad"], trace["speed_rad_s"], trace["torque_nm"],
                                trace["x_est"])
    assert run["epsilon"] == rust["rms_error_vs_reference"]
    assert list(run["fits"][-1]["coefficients"]) == rust["coefficients"]
    assert run["fits"][-1]["samples_used"] == rust["samples_used"]
    assert run["window"] == rust["window"]
    # The README's figure for the ideal 80 Hz degree-5 estimate.
    assert abs(run["epsilon"] - 0.0259) <= 5e-5


def test_streaming_estimator_equals_the_batch_run():
    trace = ferrocam.sim.simulate(estimate=True)
    run = ferrocam.estimate.run(trace["theta_rad"], trace["speed_rad_s"], trace["torque_nm"], trace["x_est"])
    est = ferrocam.estimate.Estimator()
    inertia = []
    for p, w, t, x in zip(trace["theta_rad"], trace["speed_rad_s"], trace["torque_nm"], trace["x_est"]):
        inertia.append(est.step(p, w, t, bool(x))["inertia"])
    assert np.array_equal(np.array(inertia), run["estimates"]["inertia"], equal_nan=True)
    assert list(est.last_fit) == list(run["fits"][-1]["coefficients"])
    fit = est.last_load()
    eps = ferrocam.estimate.fit_error(fit, ferrocam.load.reference(), 173.8 * np.pi / 180)
    assert eps == run["epsilon"]


def test_table1_equals_the_cli(cli, tmp_path):
    rust = cli("online", "--json", "--out", str(tmp_path))
    py = ferrocam.sim.online()
    t1 = py["table1"]
    assert t1["cycle"] == rust["optimized_cycle"]
    for d in ["forward", "backward"]:
        assert t1["online"][d]["rms"] == rust["online_vs_cycle1"][d]["rms_reduction"]
        assert t1["online"][d]["peak"] == rust["online_vs_cycle1"][d]["peak_reduction"]
        assert t1["offline"][d]["rms"] == rust["offline_vs_cycle1"][d]["rms_reduction"]
        assert t1["offline"][d]["peak"] == rust["offline_vs_cycle1"][d]["peak_reduction"]
        assert t1["online_over_offline_rms"][d] == rust["online_over_offline_rms"][d]
    assert py["epsilon"] == rust["estimate"]["normalized_rms_error"]
    change = py["mass_change"]
    assert change["online"]["forward"]["rms"] == rust["mass_change"]["online_vs_cheb5"]["forward"]["rms_reduction"]
    for mine, theirs in zip(py["cycles"], rust["cycles"]):
        assert mine["forward"]["rms_torque"] == theirs["forward"]["rms"]
        assert mine["backward"]["free_coefficients"] == theirs["backward"]["free_coefficients"]


def test_keyword_sections_override_the_config(cli, tmp_path):
    cfg = tmp_path / "gains.toml"
    cfg.write_text("[controller]\nspeed_gain = 1.3\n")
    rust = cli("simulate", str(cfg), "--cycles", "1", "--out", str(tmp_path), "--json")
    py = ferrocam.sim.simulate(cycles=1, controller={"speed_gain": 1.3})
    assert py.movements[0]["rms_torque"] == rust["movements"][0]["rms_torque"]
    # A path with a section over it: the keyword key wins.
    both = ferrocam.sim.simulate(cfg, cycles=1, controller={"speed_gain": 1.1})
    default = ferrocam.sim.simulate(cycles=1)
    assert both.movements[0]["rms_torque"] == default.movements[0]["rms_torque"]


def test_unknown_keys_and_bad_values_are_config_errors():
    with pytest.raises(ferrocam.ConfigError, match="speed_gian"):
        ferrocam.sim.simulate(cycles=1, controller={"speed_gian": 1.3})
    with pytest.raises(ferrocam.FerrocamError, match="t_ab"):
        ferrocam.optimize(cycle={"t_ab": -0.07})
    with pytest.raises(ferrocam.ConfigError, match="cannot read config file"):
        ferrocam.optimize("/nonexistent/config.toml")
    with pytest.raises(ferrocam.ArgumentError, match="controller"):
        ferrocam.sim.simulate(controller=1.3)


def test_the_trace_as_a_dataframe_with_pandas():
    # pandas is pinned in requirements-test.txt: this runs wherever the suite runs.
    import pandas as pd

    trace = ferrocam.sim.simulate(cycles=1)
    frame = trace.to_dataframe()
    assert isinstance(frame, pd.DataFrame)
    assert list(frame.columns) == list(trace.keys())
    assert frame.columns[0] == "t_s" and len(frame) == len(trace["t_s"]) > 100
    for name in trace:
        assert frame[name].dtype == trace[name].dtype, name
        assert np.array_equal(frame[name].to_numpy(), trace[name]), name


def test_the_trace_is_a_dict_of_arrays_without_pandas(monkeypatch):
    # A None entry in sys.modules makes `import pandas` raise ImportError.
    monkeypatch.setitem(sys.modules, "pandas", None)
    trace = ferrocam.sim.simulate(cycles=1)
    assert isinstance(trace, dict) and trace.movements
    assert all(isinstance(v, np.ndarray) and v.ndim == 1 for v in trace.values())
    with pytest.raises(ImportError, match="pip install pandas"):
        trace.to_dataframe()
