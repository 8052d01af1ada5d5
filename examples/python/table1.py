"""Table 1 of the on-line optimization experiment, from Python.

Runs the experiment ``ferrocam demo`` runs on the built-in pick-and-place mechanism (cheb5
in cycle 1, an inertia estimation, energy-optimal cheb7 profiles from then on, a +20 %
payload change and the re-optimization), prints the reductions of T_RMS and T_max of the
first optimized cycle against cycle 1 beside the figures F. Vanbecelaere et al. published
for their own machine ("On-line motion profile optimization for reciprocating
mechanisms", Mechanism and Machine Theory, 2022, Table 1), and draws the RMS motor torque
of every movement per cycle (matplotlib, optional).

Run:  python examples/python/table1.py [--plot FILE.png]
"""

from __future__ import annotations

import argparse

import ferrocam

# Vanbecelaere et al. (2022), Table 1: on-line A→B, on-line B→A, off-line A→B as
# (T_RMS, T_max) reductions, for their machine (not the built-in mechanism).
PUBLISHED = [(-0.352, -0.449), (-0.282, -0.161), (-0.386, -0.436)]


def percent(change: float) -> str:
    """A reduction as ``−37.0 %`` (one decimal, a true minus, no negative zero)."""
    tenths = round(1000.0 * change)
    return f"{(tenths / 10.0) if tenths else 0.0:+.1f} %".replace("-", "−")


def percent2(change: float) -> str:
    """A change as ``+0.60 %`` (two decimals, a true minus)."""
    return f"{100.0 * change:+.2f} %".replace("-", "−")


def table1(result: dict) -> str:
    t = result["table1"]
    lines = [
        (
            f"Table 1 — optimized cycle {t['cycle']} vs cycle 1 (computed in this run; the "
            "published figures are Vanbecelaere et al.'s (2022), for their own machine)"
        ),
        "           on-line            off-line (true J_l)   published on-line  published off-line",
        "           A→B       B→A      A→B       B→A        A→B       B→A      A→B",
    ]
    for m, (label, key) in enumerate([("T_RMS", "rms"), ("T_max", "peak")]):
        cells = [
            percent(t["online"]["forward"][key]),
            percent(t["online"]["backward"][key]),
            percent(t["offline"]["forward"][key]),
            percent(t["offline"]["backward"][key]),
        ]
        published = [percent(p[m]) for p in PUBLISHED]
        lines.append(
            f"  {label}  " + "  ".join(f"{c:>8}" for c in cells)
            + "     " + "  ".join(f"{c:>8}" for c in published)
        )
    gap = t["online_over_offline_rms"]
    lines.append(
        "  on-line T_RMS over the off-line optimum: "
        f"A→B {percent2(gap['forward'])}, B→A {percent2(gap['backward'])}"
    )
    return "\n".join(lines)


def plot(result: dict, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cycles = [c["cycle"] for c in result["cycles"]]
    fig, ax = plt.subplots(figsize=(7, 4))
    for key, label in [("forward", "A→B"), ("backward", "B→A")]:
        ax.plot(cycles, [c[key]["rms_torque"] for c in result["cycles"]], "o-", label=label)
    change = result["mass_change"]
    if change is not None:
        ax.axvline(change["estimation_cycle"] - 0.5, color="grey", ls=":", label="payload +20 %")
    ax.set_xlabel("cycle")
    ax.set_ylabel("RMS motor torque T_RMS [N·m]")
    ax.set_title("On-line optimization on the built-in mechanism")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"  wrote {path}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plot", metavar="FILE", help="draw T_RMS per cycle into FILE (needs matplotlib)")
    args = parser.parse_args()
    result = ferrocam.sim.online()
    print(table1(result))
    if args.plot:
        plot(result, args.plot)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
