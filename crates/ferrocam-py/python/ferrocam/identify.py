"""Identification: ARX models by least squares (``arx_ls``) and instrumental variables
(``arx_iv``), and the pendulum inertia test (``pendulum``)."""

from ._ferrocam import ArxEstimate
from ._ferrocam import identify_arx_iv as arx_iv
from ._ferrocam import identify_arx_ls as arx_ls
from ._ferrocam import identify_pendulum as pendulum

__all__ = ["ArxEstimate", "arx_iv", "arx_ls", "pendulum"]
