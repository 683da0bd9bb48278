"""Geometry and kinematics of toroidal variators (kernels on arrays, SI).

Meridian-plane geometry of a toroidal cavity (docs/model.md §1.2, eqs. of [A] §2): the
torus generating circle has radius :math:`r_0` and its centre C at radius
:math:`r_0(1+k)` from the main axis; the roller tilt :math:`\\gamma` moves the input
and output contacts to the angular positions :math:`\\psi_1 = \\theta+\\gamma` and
:math:`\\psi_3 = \\theta-\\gamma` on the generating circle.

References
----------
.. [A] F. Bottiglione et al., "Mechanical hybrid KERS based on toroidal traction
   drives", Adv. Tribol. 2013, Article 918387, doi:10.1155/2013/918387.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "contact_radius",
    "geometric_ratio",
    "input_spin_coefficient",
    "output_spin_coefficient",
    "tilt_angle_for_ratio",
]


def contact_radius(contact_angle, cavity_radius, aspect_ratio):
    r"""Radial coordinate of a roller–disc contact.

    .. math:: r_i = r_0\,(1 + k - \cos\psi_i)

    Parameters
    ----------
    contact_angle : array_like
        :math:`\psi_i` on the generating circle, from the inward radial direction. [rad]
    cavity_radius : float
        :math:`r_0`. [m]
    aspect_ratio : float
        :math:`k = e/r_0`. [-]

    Returns
    -------
    ndarray
        [m]
    """
    return cavity_radius * (1.0 + aspect_ratio - np.cos(contact_angle))


def geometric_ratio(tilt_angle, half_cone_angle, aspect_ratio):
    r"""Geometric speed ratio :math:`s_{rID} = r_1/r_3` at tilt :math:`\gamma` (rolling without creep).

    Parameters
    ----------
    tilt_angle : array_like
        :math:`\gamma`. [rad]
    half_cone_angle : float
        :math:`\theta`. [rad]
    aspect_ratio : float
        :math:`k`. [-]

    Returns
    -------
    ndarray
        [-]
    """
    tilt_angle = np.asarray(tilt_angle, dtype=float)
    c = 1.0 + aspect_ratio
    return (c - np.cos(half_cone_angle + tilt_angle)) / (c - np.cos(half_cone_angle - tilt_angle))


def tilt_angle_for_ratio(ratio, half_cone_angle, aspect_ratio):
    r"""Tilt angle :math:`\gamma` that gives the geometric ratio :math:`s_{rID} = r_1/r_3`.

    Closed form: with :math:`c = 1+k`, :math:`r_1 = s\,r_3` reads
    :math:`A\cos\gamma + B\sin\gamma = C` with :math:`A = (s-1)\cos\theta`,
    :math:`B = (s+1)\sin\theta`, :math:`C = c(s-1)`, whose root near zero tilt is
    :math:`\gamma = \operatorname{atan2}(B, A) - \arccos\left(C/\sqrt{A^2+B^2}\right)`.

    Parameters
    ----------
    ratio : array_like
        Geometric ratio, > 0. [-]
    half_cone_angle : float
        [rad]
    aspect_ratio : float
        [-]

    Returns
    -------
    ndarray
        [rad]; NaN where the ratio cannot be reached.
    """
    s = np.asarray(ratio, dtype=float)
    c = 1.0 + aspect_ratio
    A = (s - 1.0) * np.cos(half_cone_angle)
    B = (s + 1.0) * np.sin(half_cone_angle)
    C = c * (s - 1.0)
    with np.errstate(invalid="ignore"):
        return np.arctan2(B, A) - np.arccos(C / np.hypot(A, B))


def input_spin_coefficient(contact_angle, aspect_ratio, roller_radius_ratio, spin_axis_angle, creep=0.0):
    r"""Spin coefficient of the power-input roller–disc contact (docs/model.md §1.3).

    .. math:: \sigma_{21} = \sin\psi_1 - (1 - C_{r,in})\,\frac{r_1}{r_2}\cos\theta_r,
       \qquad \frac{r_1}{r_2} = \frac{1+k-\cos\psi_1}{r_2/r_0}

    General form for the three variators; [A] eq. 2 is the DFTV case
    (:math:`(r_1/r_2)\cos\theta_r = (1+k-\cos\psi_1)/(1+k)`). The spin angular
    velocity (roller − disc, about the normal) is :math:`-\sigma_{21}\omega_1`.

    Parameters
    ----------
    contact_angle : array_like
        :math:`\psi_1`. [rad]
    aspect_ratio : float
        :math:`k`. [-]
    roller_radius_ratio : float
        :math:`r_2/r_0`. [-]
    spin_axis_angle : float
        :math:`\theta_r`. [rad]
    creep : array_like
        :math:`C_{r,in}`. [-]

    Returns
    -------
    ndarray
        :math:`\sigma_{21}`, per unit input disc speed. [-]
    """
    psi = np.asarray(contact_angle, dtype=float)
    ratio = (1.0 + aspect_ratio - np.cos(psi)) / roller_radius_ratio
    return np.sin(psi) - (1.0 - np.asarray(creep)) * ratio * np.cos(spin_axis_angle)


def output_spin_coefficient(contact_angle, aspect_ratio, roller_radius_ratio, spin_axis_angle, creep=0.0):
    r"""Spin coefficient of the power-output roller–disc contact (docs/model.md §1.3).

    .. math:: \sigma_{23} = \sin\psi_3 - \frac{r_3}{r_2}\frac{\cos\theta_r}{1 - C_{r,out}}

    The spin angular velocity is :math:`-\sigma_{23}\omega_3`. Parameters as
    :func:`input_spin_coefficient`, with :math:`\psi_3` and :math:`C_{r,out}`.

    Returns
    -------
    ndarray
        :math:`\sigma_{23}`, per unit output disc speed. [-]
    """
    psi = np.asarray(contact_angle, dtype=float)
    ratio = (1.0 + aspect_ratio - np.cos(psi)) / roller_radius_ratio
    return np.sin(psi) - ratio * np.cos(spin_axis_angle) / (1.0 - np.asarray(creep))
