"""Rest-to-rest motion laws on scaled axes x, φ ∈ [−1, 1]: Chebyshev profiles of any
degree 5…31 and the classic laws, evaluated on arrays (``Law.evaluate``) or over a stroke
[rad] in a time [s] (``Law.movement``)."""

from ._ferrocam import Law
from ._ferrocam import profile_characteristic_values as characteristic_values
from ._ferrocam import profile_chebyshev as chebyshev
from ._ferrocam import profile_classic as classic


def cheb5(direction: str = "forward") -> Law:
    """The quintic cheb5 profile (identical to the 3-4-5 polynomial)."""
    return chebyshev(None, direction)


__all__ = ["Law", "characteristic_values", "cheb5", "chebyshev", "classic"]
