"""Load models: J_l(θ) [kg·m²], dJ_l/dθ [kg·m²/rad] and T_l(θ) [N·m] at motor angles θ
[rad] measured from position A, reflected to the motor."""

from ._ferrocam import Load
from ._ferrocam import load_constant as constant
from ._ferrocam import load_polynomial as polynomial
from ._ferrocam import load_reference as reference
from ._ferrocam import load_slider_crank as slider_crank
from ._ferrocam import load_table as table

__all__ = ["Load", "constant", "polynomial", "reference", "slider_crank", "table"]
