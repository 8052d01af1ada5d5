"""The closed-loop servo axis over whole point-to-point cycles, and the on-line
optimization experiment (what ``ferrocam demo`` runs)."""

from __future__ import annotations

from os import PathLike
from typing import Any

from ._ferrocam import sim_online as online
from ._ferrocam import sim_simulate as _simulate


class Trace(dict):
    """The trace of a simulation: a dict of 1-D arrays named as the columns of
    ``trace.csv`` (t_s [s], theta_ref_rad, theta_rad, theta_load_rad [rad], speed_rad_s
    [rad/s], torque_nm, torque_inj_nm [N·m], x_ab, x_b, x_ba, x_a, x_est as 0/1), with the figures of every
    movement in ``movements``."""

    movements: list[dict[str, Any]]

    def to_dataframe(self):
        """The trace as a pandas DataFrame, one column per array in the order of
        ``trace.csv`` (pandas is optional: ImportError without it)."""
        try:
            import pandas as pd
        except ImportError as e:
            raise ImportError(
                "Trace.to_dataframe needs pandas (pip install pandas, or the [pandas] extra); "
                "the trace itself is a dict of numpy arrays"
            ) from e

        return pd.DataFrame(dict(self))


def simulate(
    config: str | PathLike[str] | None = None,
    *,
    cycles: int | None = None,
    profile: str = "cheb5",
    estimate: bool = False,
    noise: bool = False,
    **sections: dict[str, Any],
) -> Trace:
    """Simulates the closed loop over ``cycles`` cycles. ``config`` is a TOML path (None:
    the built-in reference); keyword sections override its keys, e.g.
    ``controller={"speed_gain": 1.2}``. ``profile`` is "cheb5" or "optimized"; ``estimate``
    makes the backward movement of ``[simulation] estimation_cycle`` the slowed estimation
    movement with torque injection; ``noise`` adds the measurement realism. Returns a
    :class:`Trace` (a dict of arrays; ``.movements``, ``.to_dataframe()``)."""
    columns, movements = _simulate(
        config, cycles=cycles, profile=profile, estimate=estimate, noise=noise, **sections
    )
    trace = Trace(columns)
    trace.movements = movements
    return trace


__all__ = ["Trace", "online", "simulate"]
