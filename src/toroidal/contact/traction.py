"""Traction, lateral force, spin moment and dissipation of EHL contacts.

The film shear stress is the Bair–Winer stress of the local shear rate
:math:`|\\Delta v|/h` (eq. A-16), directed along the local sliding velocity
:math:`\\Delta v` = (roller − disc) surface velocity; it acts on the disc in that
direction.  For a roller–disc contact with creep and spin (MODEL.md §1.7):

.. math:: \\Delta v(x, y) = (\\Delta v_0 - \\omega_s y)\\,\\hat x + \\omega_s x\\,\\hat y

and the integrals over the Hertz ellipse are (MODEL.md §1.8)

.. math:: F_x = \\iint \\tau_x\\,dA,\\quad F_y = \\iint \\tau_y\\,dA,\\quad
   M_n = \\iint (x\\tau_y - y\\tau_x)\\,dA,\\quad D = \\iint \\tau\\cdot\\Delta v\\,dA

evaluated with a fixed rule on the unit disc (:mod:`toroidal.contact.quadrature`) mapped
to the ellipse and appended as trailing axes, batched over any number of operating points.

The pressure-dependent part of the integrand (limiting stress, viscosity over film
thickness) depends only on the radial node, so it is evaluated on (n, n_radial) and
broadcast over the angular nodes.
"""

from __future__ import annotations

import importlib.util
import os
from dataclasses import dataclass

import numpy as np

from toroidal.contact.quadrature import LineQuadrature, disc_quadrature, line_quadrature

__all__ = [
    "BACKENDS",
    "EllipseIntegrals",
    "default_backend",
    "ellipse_integrals",
    "line_traction",
]

#: Number of quadrature values processed at once (keeps temporaries cache-sized).
_CHUNK_VALUES = 1 << 16
#: Radial split used when the spin pole lies outside the ellipse (or there is no spin):
#: puts half the radial nodes in the outer band rho > 0.8 (u < 0.6) where the film turns
#: from Newtonian (low pressure at the edge) to plastic; best of 0.5/0.8/0.9/0.95 in the
#: convergence study of tests/contact/test_quadrature.py.
_DEFAULT_SPLIT = 0.8


#: Implementations of :func:`ellipse_integrals`.
BACKENDS = ("numba", "numpy")


def default_backend() -> str:
    """``"numba"`` if numba imports and ``TOROIDAL_BACKEND`` is not ``"numpy"``, else ``"numpy"``."""
    if os.environ.get("TOROIDAL_BACKEND", "").lower() == "numpy":
        return "numpy"
    return "numba" if importlib.util.find_spec("numba") is not None else "numpy"


def _use_compiled(backend, lubricant) -> bool:
    from toroidal.rheology.fluids import Lubricant

    backend = backend or default_backend()
    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
    return backend == "numba" and type(lubricant) is Lubricant


@dataclass(frozen=True)
class EllipseIntegrals:
    """Film forces on the disc of a batch of elliptical contacts.

    Attributes
    ----------
    force_x : ndarray
        Along the rolling direction x. [N]
    force_y : ndarray
        Transverse (zero by symmetry; a check). [N]
    spin_moment : ndarray
        Moment about the contact normal. [N m]
    dissipation : ndarray
        :math:`\\iint \\tau\\cdot\\Delta v\\,dA`, >= 0. [W]
    """

    force_x: np.ndarray
    force_y: np.ndarray
    spin_moment: np.ndarray
    dissipation: np.ndarray


def ellipse_integrals(
    semi_axis_x, semi_axis_y, max_pressure, film_thickness, sliding_speed, spin_speed, lubricant, quadrature=None,
    backend=None,
) -> EllipseIntegrals:
    """Integrate the film shear over a batch of elliptical contacts.

    Parameters
    ----------
    semi_axis_x, semi_axis_y : array_like
        Hertz semi-axes along x (rolling) and y. [m]
    max_pressure : array_like
        Peak Hertz pressure; the pressure is Hertzian over the whole ellipse. [Pa]
    film_thickness : array_like
        Film thickness that carries the shear (central film, MODEL.md §5 item 7). [m]
    sliding_speed : array_like
        :math:`\\Delta v_0`, (roller − disc) speed along x at the contact centre. [m/s]
    spin_speed : array_like
        :math:`\\omega_s`, (roller − disc) angular velocity about the normal. [rad/s]
    lubricant : toroidal.rheology.fluids.Lubricant
    quadrature : DiscQuadrature, optional
        Default :func:`~toroidal.contact.quadrature.disc_quadrature` ().
    backend : {"numba", "numpy"}, optional
        Default: :func:`default_backend` (compiled where numba is installed and the
        lubricant is a :class:`~toroidal.rheology.fluids.Lubricant`).

    Returns
    -------
    EllipseIntegrals
        Forces and moment on the disc, and the dissipated power, flattened to shape (n,).

    Notes
    -----
    The sliding direction turns around the spin pole :math:`(0, \\Delta v_0/\\omega_s)`,
    where the integrand has a point singularity; the radial rule is split at the pole's
    normalised radius so that each radial segment integrates a smooth function
    (the unsplit rule converges only as :math:`N^{-2}` there).
    """
    q = quadrature or disc_quadrature()
    arrays = np.broadcast_arrays(semi_axis_x, semi_axis_y, max_pressure, film_thickness, sliding_speed, spin_speed)
    a_all, b_all, p_all, h_all, s_all, w_all = (np.ravel(v).astype(float) for v in arrays)
    n = a_all.size
    with np.errstate(divide="ignore", invalid="ignore"):
        pole = np.abs(s_all / (w_all * b_all))
    split_all = np.where(pole < 1.0, pole, _DEFAULT_SPLIT)
    if _use_compiled(backend, lubricant):
        from toroidal.contact.traction_numba import ellipse_integrals_compiled

        return EllipseIntegrals(*ellipse_integrals_compiled(a_all, b_all, p_all, h_all, s_all, w_all, split_all, q, lubricant))
    out = np.empty((4, n))
    step = max(1, _CHUNK_VALUES // q.size)
    cos_phi, sin_phi = q.cos_angle, q.sin_angle
    for start in range(0, n, step):
        sl = slice(start, min(n, start + step))
        u, rho, wr = q.radial_rule(split_all[sl])
        p = p_all[sl, None] * u
        tau_l = lubricant.limiting_shear_stress(p)
        factor = (lubricant.viscosity(p) / (h_all[sl, None] * tau_l))[:, :, None]
        a = a_all[sl, None, None]
        b = b_all[sl, None, None]
        s0 = s_all[sl, None, None]
        w = w_all[sl, None, None]
        x = (a * rho[:, :, None]) * cos_phi
        y = (b * rho[:, :, None]) * sin_phi
        vx = s0 - w * y
        vy = w * x
        speed = np.sqrt(vx * vx + vy * vy)
        tau = np.expm1(-factor * speed)
        tau *= -tau_l[:, :, None]
        dissipation = np.einsum("nij,nij,ni->n", tau, speed, wr)
        # tau / |dv| is finite at |dv| -> 0 (Newtonian limit); where |dv| == 0 exactly, tau == 0.
        np.maximum(speed, 1e-300, out=speed)
        tau /= speed
        tau *= wr[:, :, None]
        fx = np.einsum("nij,nij->n", tau, vx)
        fy = np.einsum("nij,nij->n", tau, vy)
        mn = np.einsum("nij,nij->n", tau, x * vy - y * vx)
        area = a_all[sl] * b_all[sl]
        out[0, sl] = fx * area
        out[1, sl] = fy * area
        out[2, sl] = mn * area
        out[3, sl] = dissipation * area
    return EllipseIntegrals(*out)


def line_traction(
    half_width, max_pressure, film_thickness, sliding_speed, load_per_length, lubricant, quadrature: LineQuadrature | None = None
):
    r"""Traction coefficient and dissipation of a Hertz line contact with uniform sliding.

    .. math:: \mu_c = \frac{1}{w'}\int_{-b_l}^{b_l}\tau_e\!\left(p(x), \frac{|\Delta v_c|}{h}\right)dx,
       \quad p(x) = p_H\sqrt{1-x^2/b_l^2}

    The sign of :math:`\mu_c` is that of ``sliding_speed`` (no spin: MODEL.md §1.2).

    Parameters
    ----------
    half_width : array_like
        :math:`b_l`. [m]
    max_pressure : array_like
        :math:`p_H`. [Pa]
    film_thickness : array_like
        [m]
    sliding_speed : array_like
        :math:`\Delta v_c`. [m/s]
    load_per_length : array_like
        :math:`w'`. [N/m]
    lubricant : toroidal.rheology.fluids.Lubricant
    quadrature : LineQuadrature, optional

    Returns
    -------
    traction_coefficient : ndarray
        :math:`\mu_c`. [-]
    dissipation_per_length : ndarray
        :math:`\int \tau |\Delta v_c| dx`. [W/m]
    """
    quadrature = quadrature or line_quadrature()
    half_width, max_pressure, film_thickness, sliding_speed, load_per_length = np.broadcast_arrays(
        *(np.asarray(v, dtype=float) for v in (half_width, max_pressure, film_thickness, sliding_speed, load_per_length))
    )
    p = max_pressure[..., None] * quadrature.pressure_factor
    tau = lubricant.shear_stress(np.abs(sliding_speed)[..., None] / film_thickness[..., None], p)
    force = half_width * (tau @ quadrature.weight)
    mu = np.sign(sliding_speed) * force / load_per_length
    return mu, force * np.abs(sliding_speed)
