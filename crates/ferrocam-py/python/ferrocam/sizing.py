"""Motor and gear sizing: the cycle figures of a law against the motor's ratings."""

from ._ferrocam import sizing_cycle_figures as cycle_figures

__all__ = ["cycle_figures"]
