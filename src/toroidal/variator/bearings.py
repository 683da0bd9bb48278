"""Roller bearing friction: SKF constant-coefficient estimate.

References
----------
.. [1] SKF General Catalogue 5000 E, 2003, "Friction": M = 0.5 mu P d.
"""

from __future__ import annotations

from dataclasses import dataclass

from toroidal.errors import check_positive

__all__ = ["Bearing", "bearing_friction_torque"]


def bearing_friction_torque(load, friction_coefficient, bore):
    r"""Friction torque of a rolling bearing, SKF constant-coefficient estimate.

    .. math:: M = \tfrac12\,\mu_b\,P\,d

    Parameters
    ----------
    load : array_like
        Equivalent bearing load :math:`P`. [N]
    friction_coefficient : float
        Constant friction coefficient :math:`\mu_b` of the bearing type. [-]
    bore : float
        Bore diameter :math:`d`. [m]

    Returns
    -------
    ndarray
        [N m]
    """
    return 0.5 * friction_coefficient * load * bore


@dataclass(frozen=True)
class Bearing:
    """One bearing of a roller, with its load proportional to the contact normal load.

    Parameters
    ----------
    kind : str
        Bearing type, for the record (e.g. ``"radial cylindrical roller"``).
    load_factor : float
        Equivalent load over the roller–disc normal load, :math:`P / F_N`. [-]
    friction_coefficient : float
        SKF constant friction coefficient. [-]
    bore : float
        Bore diameter. [m]
    """

    kind: str
    load_factor: float
    friction_coefficient: float
    bore: float

    def __post_init__(self):
        check_positive("bearing.load_factor", self.load_factor)
        check_positive("bearing.friction_coefficient", self.friction_coefficient)
        check_positive("bearing.bore", self.bore)

    def friction_torque(self, normal_load):
        """Friction torque at roller–disc normal load ``normal_load`` [N]. [N m]"""
        return bearing_friction_torque(self.load_factor * normal_load, self.friction_coefficient, self.bore)
