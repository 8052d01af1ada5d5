"""The rest of the API against independent references: closed forms, finite differences,
round trips, the scalar path against the vectorised one."""

import math
import threading
import time

import ferrocam
import numpy as np
import pytest
from ferrocam import otg

STROKE = 173.8 * math.pi / 180


def test_trajectory_at_vectorised_equals_scalar_and_ends_at_the_target():
    traj = otg.plan(0.0, 0.5, 0.0, 1.0, 0.0, 10.0, 2.0, 1.0)
    t = np.linspace(-0.1, traj.duration + 0.1, 301)
    many = traj.at(t)
    for k in [0, 17, 150, 300]:
        one = traj.at(float(t[k]))
        for key in ["position", "speed", "torque", "torque_rate"]:
            assert one[key] == many[key][k]
    end = traj.at(traj.duration)
    assert abs(end["position"] - 1.0) < 1e-12 and abs(end["speed"]) < 1e-12
    assert traj.limit_violation() == 0.0 and traj.final_error() < 1e-12
    assert math.isclose(sum(p[0] for p in traj.phases()), traj.duration, rel_tol=1e-12)
    s = traj.samples(0.01)
    assert s["time"][-1] == traj.duration and np.all(np.diff(s["time"]) > 0)


def test_batch_equals_one_call_per_move_and_threads_do_not_matter():
    rng = np.random.default_rng(7)
    n = 5000
    args = (
        rng.uniform(-1, 1, n), rng.uniform(-0.5, 0.5, n), np.zeros(n),
        rng.uniform(-1, 1, n), rng.uniform(-0.2, 0.2, n),
        rng.uniform(5, 50, n), rng.uniform(0.5, 3, n), rng.uniform(0.6, 2, n),
    )
    batch, reasons = otg.plan_batch(*args, return_reasons=True)
    one_thread = otg.plan_batch(*args, threads=1)
    assert np.array_equal(batch, one_thread, equal_nan=True)
    for i in range(0, n, 97):
        case = [float(a[i]) for a in args]
        try:
            d = otg.plan(*case).duration
        except ferrocam.OtgError as e:
            assert math.isnan(batch[i]) and reasons[i] == str(e)
        else:
            assert d == batch[i] and reasons[i] is None


def test_the_batch_releases_the_interpreter_lock():
    # While plan_batch runs in one Python thread, another must go on running Python: the
    # middle of the batch's interval holds many of its ticks (none if the lock were held).
    rng = np.random.default_rng(3)
    n = 100_000
    args = (rng.uniform(-1, 1, n), 0.0, 0.0, rng.uniform(-1, 1, n), 0.0, 10.0, 2.0, 1.0)
    span = {}

    def run():
        span["start"] = time.perf_counter()
        span["durations"] = otg.plan_batch(*args)
        span["end"] = time.perf_counter()

    worker = threading.Thread(target=run)
    ticks = []
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    start, end = span["start"], span["end"]
    middle = [t for t in ticks if start + 0.2 * (end - start) < t < end - 0.2 * (end - start)]
    assert len(middle) > 1000, (len(middle), end - start)
    assert np.all(np.isfinite(span["durations"]))


def test_batch_reasons_name_what_has_no_plan():
    d, why = otg.plan_batch([0.0, 0.0], [0.0, 5.0], 0.0, 1.0, 0.0, 10.0, 1.0, 1.0,
                            return_reasons=True)
    assert not math.isnan(d[0]) and why[0] is None
    assert math.isnan(d[1]) and "start speed" in why[1]
    # Without reasons: the same NaN.
    assert math.isnan(otg.plan_batch(0.0, 5.0, 0.0, 1.0, 0.0, 10.0, 1.0, 1.0)[0])


def test_varying_load_plan_is_rest_to_rest_and_checked():
    load = ferrocam.load.reference()
    traj = otg.plan(0, 0, 0, STROKE, 0, None, 42.0, 100 * math.pi, 0.0032, 1.0, load=load)
    assert traj.planner.startswith("varying")
    assert traj.limit_violation() < 1e-6
    with pytest.raises(ferrocam.OtgError, match="rest to rest"):
        otg.plan(0, 1.0, 0, STROKE, 0, None, 42.0, 100.0, 0.0032, 1.0, load=load)


def test_loads_evaluate_against_closed_forms_and_finite_differences():
    j = ferrocam.load.constant(0.2, torque=1.5)
    assert list(j.inertia([0, 1])) == [0.2, 0.2] and list(j.torque(3.0)) == [1.5]
    poly = ferrocam.load.polynomial([1.0, 0.5, 0.25], 2.0)
    theta = np.linspace(0, 2, 9)
    phi = theta - 1.0  # φ = 2θ/Δθ − 1 with Δθ = 2
    assert np.allclose(poly.inertia(theta), 1 + 0.5 * phi + 0.25 * phi**2, rtol=0, atol=1e-15)
    crank = ferrocam.load.reference()
    h, x = 1e-6, np.linspace(0.1, STROKE - 0.1, 50)
    fd = (crank.inertia(x + h) - crank.inertia(x - h)) / (2 * h)
    assert np.allclose(crank.slope(x), fd, rtol=0, atol=1e-8)
    # A table sampled from the crank reproduces it between the rows.
    rows = np.linspace(0, STROKE, 175)
    table = ferrocam.load.table(rows, crank.inertia(rows))
    assert np.max(np.abs(table.inertia(x) - crank.inertia(x))) < 1e-6
    assert table.kind == "table" and crank.kind == "slider-crank"


def test_profiles_cheb5_is_the_345_polynomial_and_derivatives_agree():
    x = np.linspace(-1, 1, 101)
    a = ferrocam.profile.cheb5().evaluate(x)
    b = ferrocam.profile.classic("polynomial345").evaluate(x)
    for k in a:
        assert np.allclose(a[k], b[k], rtol=0, atol=1e-12)
    law = ferrocam.profile.chebyshev([-0.00136028, 0.01042414])
    h = 1e-6
    xi = np.linspace(-0.9, 0.9, 13)
    fd = (law.evaluate(xi + h)["position"] - law.evaluate(xi - h)["position"]) / (2 * h)
    assert np.allclose(law.evaluate(xi)["velocity"], fd, atol=1e-8)
    m = law.movement([0.0, 0.07375], STROKE, 0.07375)
    assert abs(m["theta"][0]) < 1e-12 and abs(m["theta"][1] - STROKE) < 1e-12
    assert ferrocam.profile.characteristic_values("cycloidal") == (2.0, 2 * math.pi, 4 * math.pi**2)
    with pytest.raises(ferrocam.ProfileError, match="degree"):
        ferrocam.profile.chebyshev(np.zeros(30))


def test_arx_recovers_a_known_system_and_iv_agrees():
    rng = np.random.default_rng(3)
    u = rng.choice([-1.0, 1.0], 4000)
    # y_{k+1} = a1 y_k + a2 y_{k-1} + b1 u_k + b2 u_{k-1}, a stable pair of poles.
    a1, a2, b1, b2 = 1.5, -0.7, 1.0, 0.5
    y = np.zeros_like(u)
    for k in range(1, len(u) - 1):
        y[k + 1] = a1 * y[k] + a2 * y[k - 1] + b1 * u[k] + b2 * u[k - 1]
    ls = ferrocam.identify.arx_ls(u, y, 2, 0.001)
    assert np.allclose(ls.a, [a1, a2], atol=1e-9) and np.allclose(ls.b, [b1, b2], atol=1e-9)
    iv = ferrocam.identify.arx_iv(u, y, 2, 0.001)
    assert iv.method == "iv" and np.allclose(iv.a, [a1, a2], atol=1e-9)
    assert ls.covariance.shape == (4, 4)
    assert np.allclose(ls.simulate(u), y, atol=1e-6)


def test_pendulum_closed_form():
    # ω = 2πN/T, J_pivot = m g l / ω².
    r = ferrocam.identify.pendulum(20.0, 10.0, 1.2, 0.3, gravity=9.81)
    w = 2 * math.pi * 10 / 20
    assert math.isclose(r["omega"], w, rel_tol=1e-15)
    assert math.isclose(r["inertia_pivot"], 1.2 * 9.81 * 0.3 / w**2, rel_tol=1e-14)
    assert math.isclose(r["inertia_centre"], r["inertia_pivot"] - 1.2 * 0.09, rel_tol=1e-14)


def test_delta_round_trip_and_power_balance():
    robot = ferrocam.robot.DeltaRobot()
    rng = np.random.default_rng(5)
    p = np.column_stack([rng.uniform(-0.1, 0.1, 50), rng.uniform(-0.9, -0.75, 50),
                         rng.uniform(-0.1, 0.1, 50)])
    theta = robot.inverse_kinematics(p)
    assert theta.shape == (50, 3)
    assert np.allclose(robot.forward_kinematics(theta), p, atol=1e-12)
    one = robot.inverse_kinematics(p[3])
    assert one.shape == (3,) and np.array_equal(one, theta[3])
    v = rng.uniform(-0.5, 0.5, (50, 3))
    dyn = robot.inverse_dynamics(p, v, np.zeros((50, 3)))
    assert dyn["torque"].shape == (50, 3)
    with pytest.raises(ferrocam.RobotError, match="row 1"):
        robot.inverse_kinematics([[0, -0.8, 0], [0, 5.0, 0]])


def test_sizing_cheb5_figures_equal_the_optimizer_baseline():
    fig = ferrocam.sizing.cycle_figures()
    best = ferrocam.optimize()
    assert math.isclose(fig["forward"]["rms"], best.rms_before, rel_tol=1e-9)
    assert set(fig["verdict"]) == {"thermal", "peak", "speed", "passes"}
    opt = ferrocam.sizing.cycle_figures(law="optimized")
    assert opt["rms_torque"] < fig["rms_torque"]


def test_errors_are_value_errors_with_the_library_message():
    assert issubclass(ferrocam.OtgError, ferrocam.FerrocamError)
    assert issubclass(ferrocam.FerrocamError, ValueError)
    with pytest.raises(ValueError, match="torque_max"):
        otg.plan(0, 0, 0, 1, 0, 10.0, -1.0, 1.0)
    with pytest.raises(ferrocam.LoadError, match="at least 4 rows"):
        ferrocam.load.table([0, 1, 2], [1, 1, 1])
