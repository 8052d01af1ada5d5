#!/usr/bin/env python3
"""Feasibility LPs for the sampled time-optimal cases beyond ceil(T/h) + 1 (issue 6).

For n samples of piecewise-constant jerk (zero-order hold), can the kinematic axis go from
the start to (p_f, v_f, a = 0) with the jerk, acceleration and speed within the limits?
Every state is affine in the jerks, so this is a linear programme. The limits at the
samples give a relaxation of what the sampled mode keeps; with --between the speed between
the samples is bounded too, by cutting planes: inside a sample the speed is quadratic in
time, its extremum is where the acceleration crosses zero, and for a fixed instant the
speed bound is linear in the jerks — each violated instant of the current solution is
added as a constraint (valid for every trajectory) and the LP solved again. Either way
"infeasible" proves that no trajectory of n samples exists. Checked against SPEC §5:
0.05 rad needs 106 samples, the 1 rad case 119 (105 and 118 are infeasible).

--prefix drops the end condition: if the first m samples cannot stay within the limits
(at and between the samples), no trajectory of any length can (a trajectory that ends on
(p_f, v_f, 0) within the limits can be continued with zero jerk). Prints the smallest such
m for the `grid crossing` cases of the oracle test (starts that must pass a speed limit on
the grid; `SampledTrajectory` plans them with its grid brake). Without --prefix these cases
are checked from where the grid brake (re-derived here) ends, as the oracle test counts them.

Usage (needs numpy and scipy; not part of the test suite):
  cargo test --release -p ferrocam --test otg_oracle sampled -- --nocapture \
    | grep '^no patch\|^+\|^grid crossing' > cases.txt
  python3 crates/ferrocam/tests/otg_sampled_lp.py [--between] cases.txt
  python3 crates/ferrocam/tests/otg_sampled_lp.py --prefix cases.txt
Prints, per case, ceil(T/h), the smallest feasible n up to ceil(T/h) + 8 and one mark per
n from ceil(T/h) (x proven infeasible, ? solver undecided, F feasible), or, with --prefix,
the prefix length that is infeasible.
"""
import re, sys, math
import numpy as np
from scipy.optimize import linprog

def parse(line):
    f = lambda k: float(re.search(k + r": (-?[0-9.e-]+)", line).group(1))
    lim = dict(jlo=f("torque_rate_min"), jhi=f("torque_rate_max"), alo=f("torque_min"),
               ahi=f("torque_max"), vlo=f("speed_min"), vhi=f("speed_max"))
    st = re.search(r"AxisState \{ position: (\S+), speed: (\S+), torque: (\S+) \}", line)
    tg = re.search(r"OtgTarget \{ position: (\S+), speed: (\S+) \}", line)
    h = float(re.search(r"h=(\S+)", line).group(1)); T = float(re.search(r"T=(\S+)", line).group(1))
    x0 = [float(st.group(i)) for i in (1, 2, 3)]
    return lim, x0, float(tg.group(1)), float(tg.group(2)), h, T

def states(x0, h, n):
    """(constant, gradient) of p, v, a at samples 0..n as affine functions of the jerks."""
    p = (x0[0], np.zeros(n)); v = (x0[1], np.zeros(n)); a = (x0[2], np.zeros(n))
    out = [(p, v, a)]
    for k in range(n):
        e = np.zeros(n); e[k] = 1.0
        p = (p[0] + h*v[0] + h*h/2*a[0], p[1] + h*v[1] + h*h/2*a[1] + h**3/6*e)
        v = (v[0] + h*a[0], v[1] + h*a[1] + h*h/2*e)
        a = (a[0], a[1] + h*e)
        out.append((p, v, a))
    return out

def feasible(lim, x0, h, n, end=None, between=False, rounds=400):
    """True, False (proven infeasible) or None (solver undecided). `end` = (p_f, v_f)."""
    S = states(x0, h, n)
    A_ub, b_ub = [], []
    for _, v, a in S[1:]:
        for (c, g), lo, hi in ((a, lim["alo"], lim["ahi"]), (v, lim["vlo"], lim["vhi"])):
            A_ub.append(g); b_ub.append(hi - c)
            A_ub.append(-g); b_ub.append(c - lo)
    eq = {}
    if end is not None:
        p, v, a = S[n]
        eq = dict(A_eq=np.array([p[1], v[1], a[1]]),
                  b_eq=np.array([end[0] - p[0], end[1] - v[0], -a[0]]))
    for _ in range(rounds):
        r = linprog(np.zeros(n), A_ub=np.array(A_ub), b_ub=np.array(b_ub), **eq,
                    bounds=[(lim["jlo"], lim["jhi"])]*n, method="highs",
                    options=dict(primal_feasibility_tolerance=1e-10))
        if r.status != 0:
            return False if r.status == 2 else None
        if not between:
            return True
        j, cuts = r.x, 0
        for k in range(n):
            _, (vc, vg), (ac, ag) = S[k]
            a, v = ac + ag @ j, vc + vg @ j
            tc = -a / j[k] if j[k] != 0.0 else -1.0
            if not 0.0 < tc < h:
                continue
            speed = v + a*tc + j[k]*tc*tc/2
            e = np.zeros(n); e[k] = 1.0
            g, c = vg + ag*tc + e*tc*tc/2, vc + ac*tc
            if speed > lim["vhi"] + 1e-10:
                A_ub.append(g); b_ub.append(lim["vhi"] - c); cuts += 1
            elif speed < lim["vlo"] - 1e-10:
                A_ub.append(-g); b_ub.append(c - lim["vlo"]); cuts += 1
        if cuts == 0:
            return True
    return None

def grid_brake(lim, x0, h):
    """The state after `SampledTrajectory`'s grid brake (re-derived): the fastest rising
    acceleration the grid allows, jerk min(j, (a_max - a)/h) per sample, until the speed where
    that path's acceleration crosses zero is back within the limit (mirrored for a > 0)."""
    s = 1.0 if x0[2] < 0 else -1.0
    j_up, a_hi = (lim["jhi"], lim["ahi"]) if s > 0 else (-lim["jlo"], -lim["alo"])
    v_lo = lim["vlo"] if s > 0 else -lim["vhi"]
    slack = 1e-9 * max(abs(lim["vlo"]), abs(lim["vhi"]))
    def lowest(v, a):
        while a < 0:
            j = min(j_up, (a_hi - a)/h)
            if a + h*j >= 0:
                return v - a*a/(2*j)
            v, a = v + h*a + h*h*j/2, a + h*j
        return v
    p, v, a = (s*x for x in x0)
    while lowest(v, a) < v_lo - slack:
        j = min(j_up, (a_hi - a)/h)
        p, v, a = p + h*v + h*h*a/2 + h**3*j/6, v + h*a + h*h*j/2, a + h*j
    return [s*p, s*v, s*a]

args = [a for a in sys.argv[1:] if not a.startswith("--")]
between, prefix = "--between" in sys.argv, "--prefix" in sys.argv
for line in (l for l in open(args[0]) if "T=" in l):
    lim, x0, pf, vf, h, T = parse(line)
    kind = line.split(":")[0]
    whole = math.ceil(T/h - 1e-9)
    if prefix:
        m = next((m for m in range(1, 13) if feasible(lim, x0, h, m, between=True) is False), None)
        print(f"{kind:40s} h={h:.3e} first {m} samples infeasible" if m else
              f"{kind:40s} h={h:.3e} prefixes of 1..12 samples feasible")
        continue
    if kind.startswith("grid crossing"):
        # The oracle test prints T from where the grid brake ends: the lengths from there.
        x0 = grid_brake(lim, x0, h)
    v, a = x0[1], x0[2]
    braked = (a > 0 and v + a*a/(2*-lim["jlo"]) > lim["vhi"]) or (a < 0 and v - a*a/(2*lim["jhi"]) < lim["vlo"])
    if braked:
        print(f"{kind:40s} braked start, skipped (T is after the brake for +2)"); continue
    # One mark per n from ceil(T/h): x proven infeasible, ? undecided, F feasible (last).
    marks, nmin = "", None
    for n in range(whole, whole + 9):
        f = feasible(lim, x0, h, n, end=(pf, vf), between=between)
        marks += "F" if f else ("x" if f is False else "?")
        if f:
            nmin = n
            break
    print(f"{kind:40s} ceil(T/h)={whole} min feasible n={nmin} ({'+'+str(nmin-whole) if nmin else '>+8'}) {marks} h={h:.3e}")
