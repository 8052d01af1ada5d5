"""Speed of the Python bindings' time-optimal planner.

1. ``ferrocam.otg.plan_batch`` on N random one-axis cases (kinematic: J = G = 1, so torque
   rate, torque and speed limits are jerk, acceleration and velocity limits) against a
   Python loop over ``ruckig.Ruckig.calculate`` on the same cases; the durations are
   checked to agree before anything is timed.
2. One ``ferrocam.otg.plan`` call from Python against the same call timed inside Rust
   (``_ferrocam.otg_plan_rust_seconds``) in the same process: the overhead of the binding.

Run (ruckig is needed for part 1 only):  python bench/bench_otg.py [N]
Each figure is the median of 5 runs; the machine may be shared, so the ratios (measured
side by side in one process) are the figures to quote.
"""

from __future__ import annotations

import statistics
import sys
import time

import ferrocam
import numpy as np
from ferrocam import _ferrocam, otg


def cases(n: int, seed: int = 1):
    rng = np.random.default_rng(seed)
    vmax = rng.uniform(0.5, 3.0, n)
    amax = rng.uniform(0.5, 5.0, n)
    jmax = rng.uniform(1.0, 50.0, n)
    return {
        "p0": rng.uniform(-1, 1, n),
        "v0": rng.uniform(-0.5, 0.5, n) * vmax,
        "a0": rng.uniform(-0.5, 0.5, n) * amax,
        "pf": rng.uniform(-1, 1, n),
        "vf": rng.uniform(-0.3, 0.3, n) * vmax,
        "vmax": vmax,
        "amax": amax,
        "jmax": jmax,
    }


def ferrocam_batch(c, threads=None):
    return otg.plan_batch(c["p0"], c["v0"], c["a0"], c["pf"], c["vf"], c["jmax"], c["amax"],
                          c["vmax"], threads=threads)


def ruckig_loop(c):
    import ruckig

    planner = ruckig.Ruckig(1)
    inp = ruckig.InputParameter(1)
    traj = ruckig.Trajectory(1)
    out = np.empty(len(c["p0"]))
    for i in range(len(out)):
        inp.current_position = [c["p0"][i]]
        inp.current_velocity = [c["v0"][i]]
        inp.current_acceleration = [c["a0"][i]]
        inp.target_position = [c["pf"][i]]
        inp.target_velocity = [c["vf"][i]]
        inp.target_acceleration = [0.0]
        inp.max_velocity = [c["vmax"][i]]
        inp.max_acceleration = [c["amax"][i]]
        inp.max_jerk = [c["jmax"][i]]
        result = planner.calculate(inp, traj)
        out[i] = traj.duration if result == ruckig.Result.Working else np.nan
    return out


def median_time(f, runs=5):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> int:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
    c = cases(n)
    print(f"ferrocam {ferrocam.__version__}, {n} random one-axis cases")
    ours = ferrocam_batch(c)
    try:
        import ruckig  # noqa: F401
    except ImportError:
        print("ruckig is not installed (pip install ruckig): part 1 skipped")
        ruckig_ok = False
    else:
        ruckig_ok = True
    if ruckig_ok:
        theirs = ruckig_loop(c)
        both = ~np.isnan(ours) & ~np.isnan(theirs)
        rel = np.abs(ours[both] - theirs[both]) / theirs[both]
        print(f"  planned: ferrocam {np.sum(~np.isnan(ours))}, ruckig {np.sum(~np.isnan(theirs))}; "
              f"largest relative duration difference {rel.max():.2e}")
        t_batch = median_time(lambda: ferrocam_batch(c))
        t_batch1 = median_time(lambda: ferrocam_batch(c, threads=1))
        t_ruckig = median_time(lambda: ruckig_loop(c), runs=3)
        print(f"  plan_batch (all cores)    {t_batch * 1e3:9.2f} ms  ({t_batch / n * 1e6:.3f} µs/case)")
        print(f"  plan_batch (one thread)   {t_batch1 * 1e3:9.2f} ms  ({t_batch1 / n * 1e6:.3f} µs/case)")
        print(f"  Python loop over ruckig   {t_ruckig * 1e3:9.2f} ms  ({t_ruckig / n * 1e6:.3f} µs/case)")
        print(f"  ratio ruckig loop / plan_batch: {t_ruckig / t_batch:.1f}x (one thread: {t_ruckig / t_batch1:.1f}x)")
    # Part 2: one call from Python against the same call inside Rust.
    args = (0.0, 0.5, 0.0, 1.0, 0.0, 10.0, 2.0, 1.0, 1.0, 1.0)
    repeats = 200_000
    py_times, rust_times = [], []
    for _ in range(5):
        start = time.perf_counter()
        for _ in range(repeats):
            otg.plan(*args)
        py_times.append((time.perf_counter() - start) / repeats)
        rust_times.append(_ferrocam.otg_plan_rust_seconds(repeats, *args))
    t_py, t_rust = statistics.median(py_times), statistics.median(rust_times)
    print(f"  one plan() from Python    {t_py * 1e6:9.3f} µs")
    print(f"  the same plan in Rust     {t_rust * 1e6:9.3f} µs")
    print(f"  overhead of the binding   {(t_py - t_rust) * 1e6:9.3f} µs per call")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
