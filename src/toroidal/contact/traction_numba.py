"""Compiled (numba) variant of the elliptical traction integrals.

The same equations and the same quadrature as the numpy kernel in
:mod:`toroidal.contact.traction`, fused into one loop per contact (no temporaries) and
run in parallel over the contacts of a batch. It also uses the mirror symmetry of the
contact, x -> -x (Hertz pressure even in x; sliding field (dv0 - w y, w x), so tau_x is
even and tau_y odd in x): F_x, M_n and D are twice their integrals over the half x > 0
(the angular nodes are mirror-symmetric in pairs), and F_y = 0 exactly. The numpy kernel
integrates the whole ellipse and is what the tests check F_y = 0 against. It supports the model forms of
:class:`~toroidal.rheology.fluids.Lubricant` (Roelands viscosity, linear limiting shear
stress, Bair–Winer law); the numpy kernel is the reference and the tests run both.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

__all__ = ["ellipse_integrals_compiled"]


@njit(parallel=True, cache=True)
def _kernel(a, b, p0, h, s0, w, split, seg_t, seg_w, cos_phi, sin_phi, angle_weight,
            eta0, log_ratio, pole_pressure, z, tau_l0, tau_slope, out):  # pragma: no cover - compiled
    n = a.shape[0]
    nh = seg_t.shape[0]
    nphi = cos_phi.shape[0]
    for i in prange(n):
        us = math.sqrt(1.0 - split[i] * split[i])
        fx = 0.0
        mn = 0.0
        diss = 0.0
        for seg in range(2):
            lo = 0.0 if seg == 0 else us
            width = us if seg == 0 else 1.0 - us
            for j in range(nh):
                u = lo + width * seg_t[j]
                wr = width * seg_w[j] * u * angle_weight
                rho = math.sqrt(max(1.0 - u * u, 0.0))
                p = p0[i] * u
                tl = tau_l0 + tau_slope * p
                eta = eta0 * math.exp(log_ratio * (1.0 - (1.0 + p / pole_pressure) ** z))
                k = eta / (h[i] * tl)
                ar = a[i] * rho
                br = b[i] * rho
                for m in range(nphi):
                    x = ar * cos_phi[m]
                    y = br * sin_phi[m]
                    vx = s0[i] - w[i] * y
                    vy = w[i] * x
                    sp = math.sqrt(vx * vx + vy * vy)
                    arg = k * sp
                    # exp(-40) = 4e-18 < eps/2: the saturated stress is tl to the last bit
                    tau = tl if arg > 40.0 else -tl * math.expm1(-arg)
                    diss += tau * sp * wr
                    if sp > 0.0:
                        g = tau / sp * wr
                        fx += g * vx
                        mn += g * (x * vy - y * vx)
        area = a[i] * b[i]
        out[0, i] = fx * area
        out[1, i] = 0.0  # odd in x: zero by the mirror symmetry the half-domain rule relies on
        out[2, i] = mn * area
        out[3, i] = diss * area


def ellipse_integrals_compiled(a, b, p0, h, s0, w, split, quadrature, lubricant) -> np.ndarray:
    """Run the compiled kernel on flat float64 arrays; returns shape (4, n): Fx, Fy (= 0), Mn, D."""
    out = np.empty((4, a.shape[0]))
    lub = lubricant
    half = quadrature.cos_angle > 0.0  # one node of each mirror pair (phi, pi - phi)
    if 2 * np.count_nonzero(half) != quadrature.n_angular:
        raise ValueError("the angular rule must pair its nodes under x -> -x")
    _kernel(
        a, b, p0, h, s0, w, split,
        np.asarray(quadrature.segment_nodes), np.asarray(quadrature.segment_weights),
        np.ascontiguousarray(quadrature.cos_angle[half]), np.ascontiguousarray(quadrature.sin_angle[half]),
        2.0 * float(quadrature.angle_weight),
        float(lub.viscosity_ambient), float(np.log(lub.pole_viscosity / lub.viscosity_ambient)),
        float(lub.pole_pressure), float(lub.roelands_index),
        float(lub.limiting_shear_stress_ambient), float(lub.limiting_shear_stress_slope), out,
    )
    return out
