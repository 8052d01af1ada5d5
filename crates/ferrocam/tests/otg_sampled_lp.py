#!/usr/bin/env python3
"""Feasibility LP for the sampled time-optimal cases beyond ceil(T/h) + 1 (issue 6).

For n samples of piecewise-constant jerk (zero-order hold), can the kinematic axis go from
the start to (p_f, v_f, a = 0) with the jerk, acceleration and speed within the limits at
the samples? Constraints only at the samples are a relaxation of what the sampled mode
keeps, so "infeasible" proves that no trajectory of n samples exists. Checked against
SPEC §5: 0.05 rad needs 106 samples, the 1 rad case 119 (105 and 118 are infeasible).

Usage (needs numpy and scipy; not part of the test suite):
  cargo test --release -p ferrocam --test otg_oracle sampled -- --nocapture \
    | grep '^no patch\|^+' > cases.txt
  python3 crates/ferrocam/tests/otg_sampled_lp.py cases.txt
Prints, per case, ceil(T/h) and the smallest feasible n up to ceil(T/h) + 8.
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

def feasible(lim, x0, pf, vf, h, n):
    # state components as affine functions c + g·j
    p = (x0[0], np.zeros(n)); v = (x0[1], np.zeros(n)); a = (x0[2], np.zeros(n))
    A_ub, b_ub = [], []
    for k in range(n):
        e = np.zeros(n); e[k] = 1.0
        p = (p[0] + h*v[0] + h*h/2*a[0], p[1] + h*v[1] + h*h/2*a[1] + h**3/6*e)
        v = (v[0] + h*a[0], v[1] + h*a[1] + h*h/2*e)
        a = (a[0], a[1] + h*e)
        for (c, g), lo, hi in ((a, lim["alo"], lim["ahi"]), (v, lim["vlo"], lim["vhi"])):
            A_ub.append(g); b_ub.append(hi - c)
            A_ub.append(-g); b_ub.append(c - lo)
    A_eq = [p[1], v[1], a[1]]; b_eq = [pf - p[0], vf - v[0], -a[0]]
    r = linprog(np.zeros(n), A_ub=np.array(A_ub), b_ub=np.array(b_ub), A_eq=np.array(A_eq),
                b_eq=np.array(b_eq), bounds=[(lim["jlo"], lim["jhi"])]*n, method="highs")
    return r.status == 0

for line in (l for l in open(sys.argv[1]) if "T=" in l):
    lim, x0, pf, vf, h, T = parse(line)
    kind = line.split(":")[0]
    v, a = x0[1], x0[2]
    braked = (a > 0 and v + a*a/(2*-lim["jlo"]) > lim["vhi"]) or (a < 0 and v - a*a/(2*lim["jhi"]) < lim["vlo"])
    whole = math.ceil(T/h - 1e-9)
    if braked:
        print(f"{kind:9s} braked start, skipped (T is after the brake for +2)"); continue
    res = []
    for n in range(max(1, whole - 1), whole + 9):
        if feasible(lim, x0, pf, vf, h, n):
            res.append(n); break
    nmin = res[0] if res else None
    print(f"{kind:9s} ceil(T/h)={whole} min feasible n={nmin} ({'+'+str(nmin-whole) if nmin else '>+8'}) h={h:.3e}")
