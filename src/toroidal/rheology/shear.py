"""Shear stress of the film: limiting shear stress and the Bair–Winer law.

References
----------
.. [1] S. Bair and W. O. Winer, "A rheological model for elastohydrodynamic
   contacts based on primary laboratory data", J. Lubr. Technol. 101 (1979) 258-264,
   doi:10.1115/1.3453342.
.. [2] Bottiglione et al., Adv. Tribol. 2013, eqs. 13-16, doi:10.1155/2013/918387.
"""

from __future__ import annotations

import numpy as np

__all__ = ["bair_winer_shear_stress", "limiting_shear_stress"]


def limiting_shear_stress(pressure, limiting_shear_stress_ambient, limiting_shear_stress_slope):
    r"""Limiting shear stress, linear in pressure.

    .. math:: \tau_L = \tau_{L0} + a\,p

    Parameters
    ----------
    pressure : array_like
        Pressure. [Pa]
    limiting_shear_stress_ambient : float
        :math:`\tau_{L0}`. [Pa]
    limiting_shear_stress_slope : float
        :math:`a`. [-]

    Returns
    -------
    ndarray
        Limiting shear stress. [Pa]
    """
    return limiting_shear_stress_ambient + limiting_shear_stress_slope * np.asarray(pressure)


def bair_winer_shear_stress(shear_rate, viscosity, limiting_stress):
    r"""Equivalent shear stress from the shear rate, Bair–Winer law inverted.

    The Bair–Winer law :math:`\dot\gamma = (\tau_L/\eta)\ln[1/(1-\tau/\tau_L)]`
    (eq. A-15, steady, no elastic term) inverted for the stress:

    .. math:: \tau = \tau_L\left[1 - \exp\left(-\frac{\eta\,\dot\gamma}{\tau_L}\right)\right]

    computed as ``-tau_L * expm1(-x)``: exact Newtonian limit :math:`\eta\dot\gamma`
    for small argument, and no overflow for any non-negative argument (the
    exponential only underflows to 0, so the stress saturates at :math:`\tau_L`).

    Parameters
    ----------
    shear_rate : array_like
        Magnitude of the shear rate, >= 0. [1/s]
    viscosity : array_like
        Local dynamic viscosity. [Pa s]
    limiting_stress : array_like
        Local limiting shear stress, > 0. [Pa]

    Returns
    -------
    ndarray
        Equivalent shear stress, in [0, limiting_stress). [Pa]

    Examples
    --------
    >>> float(bair_winer_shear_stress(1.0, 1e-3, 1e7))  # Newtonian limit
    0.001
    """
    limiting_stress = np.asarray(limiting_stress, dtype=float)
    return -limiting_stress * np.expm1(-np.asarray(viscosity) * np.asarray(shear_rate) / limiting_stress)
