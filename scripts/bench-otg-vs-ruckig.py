#!/usr/bin/env python3
"""The continuous time-optimal planners against Ruckig C++ and rsruckig on the same cases.

Builds what it needs itself: `pip install ruckig==0.19.4` (Ruckig's own Python wheel, the
C++ library compiled) if that version is not importable, and
`cargo build --release -p ferrocam --example otg_timing`. Then, in ROUNDS interleaved
rounds, it times the first N cases of an oracle test's random set (kinematic axes, see
crates/ferrocam/tests/common/otg_cases.rs): with --dofs 1 (the default) one axis, with
--dofs 3 three axes synchronised in time (the cases of the benchmark
`multi/time_sync_3dof`):

- ferrocam on every case (`ContinuousTrajectory::new` for one axis, `plan_multi` with
  `Sync::Time` for three), then rsruckig `calculate` (`Synchronization::Time`) on every
  case, in one process (`otg_timing time`), each call between two `Instant::now()`;
- Ruckig C++ `update()` after `reset()` (`Synchronization.Time`), its own
  `OutputParameter.calculation_duration` (a steady clock around the calculation inside
  the C++ library, ns resolution).

Each case's time is the median over the rounds; the script prints the median and the
99th percentile of those over the cases, and the ratios. With --callgrind it also counts
instructions per case with valgrind's callgrind for ferrocam and rsruckig (the total of
planning the N cases minus that of only building them), the figure that does not depend
on the machine's load. It also compares the three durations case by case and lists
those that differ by more than 1e-9 relative.

Usage: scripts/bench-otg-vs-ruckig.py [--dofs 1|3] [--cases N] [--rounds R] [--callgrind]
"""

import argparse
import importlib
import os
import statistics
import subprocess
import sys
import tempfile

RUCKIG_VERSION = "0.19.4"
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def ruckig_module():
    try:
        import ruckig

        if ruckig.__version__ == RUCKIG_VERSION:
            return ruckig
    except ImportError:
        pass
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--quiet", f"ruckig=={RUCKIG_VERSION}"],
        check=True,
    )
    importlib.invalidate_caches()
    import ruckig

    return importlib.reload(ruckig)


def build():
    subprocess.run(
        ["cargo", "build", "--quiet", "--release", "-p", "ferrocam", "--example", "otg_timing"],
        cwd=ROOT,
        check=True,
    )
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
    return os.path.join(target, "release", "examples", "otg_timing")


def run(binary, *args):
    out = subprocess.run([binary, *map(str, args)], check=True, capture_output=True, text=True)
    return out.stdout.splitlines()


def percentile(values, q):
    s = sorted(values)
    return s[min(len(s) - 1, int(q * len(s)))]


def ruckig_inputs(ruckig, rows, dofs):
    """Ruckig's inputs for the printed cases: per row ten fields per axis (see otg_timing)."""
    inputs = []
    for r in rows:
        axes = [r[10 * k : 10 * k + 10] for k in range(dofs)]
        v_max, v_min, a_max, a_min, j_max, p0, v0, a0, pf, vf = map(list, zip(*axes))
        inp = ruckig.InputParameter(dofs)
        inp.synchronization = ruckig.Synchronization.Time
        inp.current_position = p0
        inp.current_velocity = v0
        inp.current_acceleration = a0
        inp.target_position = pf
        inp.target_velocity = vf
        inp.target_acceleration = [0.0] * dofs
        inp.max_velocity = v_max
        inp.min_velocity = v_min
        inp.max_acceleration = a_max
        inp.min_acceleration = a_min
        inp.max_jerk = j_max
        inputs.append(inp)
    return inputs


def ruckig_round(ruckig, inputs, dofs):
    """One pass over the cases: Ruckig's calculation_duration in ns, and the durations."""
    otg = ruckig.Ruckig(dofs, 0.001)
    out = ruckig.OutputParameter(dofs)
    times, durations = [], []
    for inp in inputs:
        otg.reset()
        result = otg.update(inp, out)
        if result not in (ruckig.Result.Working, ruckig.Result.Finished):
            raise SystemExit(f"ruckig rejects a case: {result}")
        times.append(out.calculation_duration * 1e3)
        durations.append(out.trajectory.duration)
    return times, durations


def callgrind_total(binary, dofs, n, which):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "callgrind.out")
        subprocess.run(
            ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", binary, "--dofs", str(dofs), "count", str(n), which],
            check=True,
            capture_output=True,
        )
        with open(out) as f:
            for line in f:
                if line.startswith("summary:") or line.startswith("totals:"):
                    return int(line.split()[1])
    raise SystemExit("no total in the callgrind output")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dofs", type=int, choices=(1, 3), default=1, help="axes per case")
    ap.add_argument("--cases", type=int, default=1000)
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--callgrind", action="store_true", help="also count instructions")
    args = ap.parse_args()
    n, dofs = args.cases, args.dofs

    ruckig = ruckig_module()
    binary = build()
    rows = [list(map(float, line.split())) for line in run(binary, "--dofs", dofs, "cases", n)]
    inputs = ruckig_inputs(ruckig, rows, dofs)
    ruckig_round(ruckig, inputs, dofs)  # warm-up pass, untimed

    per_case = {"ferrocam": [[] for _ in range(n)], "rsruckig": [[] for _ in range(n)], "ruckig": [[] for _ in range(n)]}
    durations = None
    for _ in range(args.rounds):
        for line in run(binary, "--dofs", dofs, "time", n, 1):
            name, *values = line.split()
            for i, v in enumerate(values):
                per_case[name][i].append(int(v))
        times, durations = ruckig_round(ruckig, inputs, dofs)
        for i, t in enumerate(times):
            per_case["ruckig"][i].append(t)

    medians = {name: [statistics.median(ts) for ts in cases] for name, cases in per_case.items()}
    print(
        f"{n} {dofs}-DoF cases, {args.rounds} interleaved rounds; "
        "per case the median over the rounds [ns]"
    )
    print(f"{'planner':33} {'median':>8} {'p99':>8}")
    labels = {
        "ferrocam": "ferrocam ContinuousTrajectory" if dofs == 1 else "ferrocam plan_multi Sync::Time",
        "rsruckig": "rsruckig calculate",
        "ruckig": f"Ruckig C++ {RUCKIG_VERSION} update",
    }
    stats = {}
    for name in ("ferrocam", "rsruckig", "ruckig"):
        m = medians[name]
        stats[name] = (statistics.median(m), percentile(m, 0.99))
        print(f"{labels[name]:33} {stats[name][0]:8.0f} {stats[name][1]:8.0f}")
    for peer in ("ruckig", "rsruckig"):
        print(
            f"ferrocam / {peer}: median {stats['ferrocam'][0] / stats[peer][0]:.2f}, "
            f"p99 {stats['ferrocam'][1] / stats[peer][1]:.2f}"
        )

    differ = []
    for i, r in enumerate(rows):
        ours, rs, cpp = r[10 * dofs], r[10 * dofs + 1], durations[i]
        if abs(ours - cpp) > 1e-9 * max(cpp, 1e-3) or abs(ours - rs) > 1e-9 * max(rs, 1e-3):
            differ.append((i, ours, rs, cpp))
    print(f"durations differing by more than 1e-9 relative: {len(differ)} of {n}")
    for i, ours, rs, cpp in differ:
        print(f"  case {i}: ferrocam {ours!r} rsruckig {rs!r} ruckig {cpp!r}")

    if args.callgrind:
        base = callgrind_total(binary, dofs, n, "none")
        counts = {w: (callgrind_total(binary, dofs, n, w) - base) / n for w in ("ferrocam", "rsruckig")}
        print(
            f"callgrind instructions per case: ferrocam {counts['ferrocam']:.0f}, "
            f"rsruckig {counts['rsruckig']:.0f} (ratio {counts['ferrocam'] / counts['rsruckig']:.2f})"
        )


if __name__ == "__main__":
    main()
