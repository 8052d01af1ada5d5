"""The on-line inertia estimator: streaming (``Estimator.step`` once per controller
sample) or over whole arrays (``run``), and the fit error ε."""

from ._ferrocam import Estimator
from ._ferrocam import estimate_fit_error as fit_error
from ._ferrocam import estimate_run as run

__all__ = ["Estimator", "fit_error", "run"]
