"""Compiled (numba) variant of the elliptical traction integrals.

The same equations and the same quadrature as the numpy kernel in
:mod:`toroidal.contact.traction`, fused into one loop per contact (no temporaries), serial over the contacts of a batch
(parallel threads only on request, see :func:`toroidal.contact.traction.set_parallel_kernel`). It also uses the mirror symmetry of the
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


@njit(cache=True)  # serial: see docs/quadrature.md (threads collapse on a shared machine)
def _kernel(a, b, p0, h, s0, w, split, seg_t, seg_w, cos_phi, sin_phi, angle_factor, angle_weight,
            eta0, log_ratio, pole_pressure, z, tau_l0, tau_slope, out):  # pragma: no cover - compiled
    n = a.shape[0]
    nh = seg_t.shape[0]
    nphi = cos_phi.shape[0]
    for i in range(n):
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
                    wm = wr * angle_factor[m]
                    diss += tau * sp * wm
                    if sp > 0.0:
                        g = tau / sp * wm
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
        np.ascontiguousarray(quadrature.angle_factor[half]), 2.0 * float(quadrature.angle_weight),
        float(lub.viscosity_ambient), float(np.log(lub.pole_viscosity / lub.viscosity_ambient)),
        float(lub.pole_pressure), float(lub.roelands_index),
        float(lub.limiting_shear_stress_ambient), float(lub.limiting_shear_stress_slope), out,
    )
    return out


# --------------------------------------------------------------------------- prepared contacts
# Fixed radial nodes (the rule's split does not move with the state): the pressure-dependent
# fields tau_L and eta / (h tau_L) at each radial node are inputs, computed once per contact
# geometry (toroidal.contact.traction.prepare_ellipse). The loop over the radial nodes is the
# inner one, over contiguous rows of those fields, and is branch-free so that LLVM vectorises it:
# 1 - exp(-x) is evaluated by `_one_minus_exp_neg` (polynomial and squarings, no library call).

#: 1/k! for the Taylor polynomial of expm1 of degree 13 (Horner, innermost first).
_INV_FACT = tuple(1.0 / math.factorial(k) for k in range(1, 14))


@njit(inline="always", fastmath=True)
def _one_minus_exp_neg(x):  # pragma: no cover - compiled
    """``-expm1(-x)`` for x >= 0 to ~1e-15 relative, branch-free (vectorisable).

    expm1(y) for y = -min(x, 40)/64 in [-0.625, 0] from its Taylor polynomial of degree 13
    (remainder < 2e-14 relative), then six doublings e^{2y} - 1 = d (d + 2), which keep the
    relative accuracy of d (no cancellation at small x, unlike 1 - exp(-x)). Beyond x = 40
    the result is 1 - 4e-18, i.e. 1 to the last bit.
    """
    y = -min(x, 40.0) * 0.015625
    d = _INV_FACT[12]
    d = _INV_FACT[11] + y * d
    d = _INV_FACT[10] + y * d
    d = _INV_FACT[9] + y * d
    d = _INV_FACT[8] + y * d
    d = _INV_FACT[7] + y * d
    d = _INV_FACT[6] + y * d
    d = _INV_FACT[5] + y * d
    d = _INV_FACT[4] + y * d
    d = _INV_FACT[3] + y * d
    d = _INV_FACT[2] + y * d
    d = _INV_FACT[1] + y * d
    d = y * (_INV_FACT[0] + y * d)
    d = d * (d + 2.0)
    d = d * (d + 2.0)
    d = d * (d + 2.0)
    d = d * (d + 2.0)
    d = d * (d + 2.0)
    d = d * (d + 2.0)
    return -d


@njit(inline="always", fastmath=True)
def _prepared_one(q, i, a, b, tl, k, s0, w, rho, wr, cphi, sphi, fphi, out):  # pragma: no cover - compiled
    nr = rho.shape[0]
    sq = s0[q]
    wq = w[q]
    fx = 0.0
    mn = 0.0
    diss = 0.0
    for m in range(cphi.shape[0]):
        ac = a[i] * cphi[m]
        bs = b[i] * sphi[m]
        fxm = 0.0
        mnm = 0.0
        dm = 0.0
        for j in range(nr):
            x = ac * rho[j]
            y = bs * rho[j]
            vx = sq - wq * y
            vy = wq * x
            sp = math.sqrt(vx * vx + vy * vy)
            tau = tl[i, j] * _one_minus_exp_neg(k[i, j] * sp)
            dm += tau * sp * wr[j]
            # tau / sp is finite as sp -> 0 (Newtonian limit); where sp == 0 exactly, tau == 0
            g = tau / max(sp, 1e-300) * wr[j]
            fxm += g * vx
            mnm += g * (x * vy - y * vx)
        fx += fphi[m] * fxm
        mn += fphi[m] * mnm
        diss += fphi[m] * dm
    area = a[i] * b[i]
    out[0, q] = fx * area
    out[1, q] = 0.0  # odd in x: zero by the mirror symmetry of the half-domain rule
    out[2, q] = mn * area
    out[3, q] = diss * area


@njit(cache=True, fastmath=True)
def _prepared_serial(rows, a, b, tl, k, s0, w, rho, wr, cphi, sphi, fphi, out):  # pragma: no cover - compiled
    for q in range(rows.shape[0]):
        _prepared_one(q, rows[q], a, b, tl, k, s0, w, rho, wr, cphi, sphi, fphi, out)


@njit(cache=True, fastmath=True, parallel=True)
def _prepared_parallel(rows, a, b, tl, k, s0, w, rho, wr, cphi, sphi, fphi, out):  # pragma: no cover - compiled
    for q in prange(rows.shape[0]):
        _prepared_one(q, rows[q], a, b, tl, k, s0, w, rho, wr, cphi, sphi, fphi, out)


def prepared_integrals_compiled(rows, a, b, tl, k, s0, w, rho, wr, quadrature, parallel=False) -> np.ndarray:
    """Compiled kernel of prepared contacts on flat float64 arrays; returns shape (4, n): Fx, Fy (= 0), Mn, D.

    ``rows`` (int64, shape (n,)) selects the prepared contact of each evaluation; ``rho``
    and ``wr`` are the fixed radial nodes and weights (whole-circle angular weight included).
    """
    half = quadrature.cos_angle > 0.0  # one node of each mirror pair (phi, pi - phi)
    if 2 * np.count_nonzero(half) != quadrature.n_angular:
        raise ValueError("the angular rule must pair its nodes under x -> -x")
    out = np.empty((4, rows.shape[0]))
    kernel = _prepared_parallel if parallel else _prepared_serial
    kernel(rows, a, b, tl, k, s0, w, rho, 2.0 * wr,
           np.ascontiguousarray(quadrature.cos_angle[half]), np.ascontiguousarray(quadrature.sin_angle[half]),
           np.ascontiguousarray(quadrature.angle_factor[half]), out)
    return out


# --------------------------------------------------------------------------- spin-pole rule
# States whose spin pole (0, q) lies inside the inner disc rho < split (|q| < max_pole) integrate
# the inner disc on rays from the pole (toroidal.contact.quadrature.PoleRule): the sliding
# direction is constant along each ray, so the integrand is smooth there. The nodes move with q,
# so their fields come from per-geometry polynomial fits in u over [u_s, 1] (degree 10,
# toroidal.contact.traction.FIT_DEGREE, built by prepare_ellipse): ln(eta / (h tau_L)) and tau_L. The outer ring keeps
# the centred rule's fixed nodes and prepared fields.

@njit(inline="always", fastmath=True)
def _exp_bounded(y):  # pragma: no cover - compiled
    """exp(y) for |y| <= 40 (clamped), branch-free (vectorisable): 1 + expm1(y), so ~1e-13
    relative above 0 and ~1e-16 absolute below (the kernel centres y on the fit's middle)."""
    return 1.0 - _one_minus_exp_neg_signed(y)


@njit(inline="always", fastmath=True)
def _one_minus_exp_neg_signed(y):  # pragma: no cover - compiled
    """-expm1(y) for |y| <= 40 (clamped): Taylor of expm1 at y/64 and six doublings."""
    z = max(min(y, 40.0), -40.0) * 0.015625
    d = _INV_FACT[12]
    d = _INV_FACT[11] + z * d
    d = _INV_FACT[10] + z * d
    d = _INV_FACT[9] + z * d
    d = _INV_FACT[8] + z * d
    d = _INV_FACT[7] + z * d
    d = _INV_FACT[6] + z * d
    d = _INV_FACT[5] + z * d
    d = _INV_FACT[4] + z * d
    d = _INV_FACT[3] + z * d
    d = _INV_FACT[2] + z * d
    d = _INV_FACT[1] + z * d
    d = z * (_INV_FACT[0] + z * d)
    d = d * (d + 2.0)
    d = d * (d + 2.0)
    d = d * (d + 2.0)
    d = d * (d + 2.0)
    d = d * (d + 2.0)
    d = d * (d + 2.0)
    return -d


@njit(inline="always", fastmath=True)
def _poly10(c, i, v):  # pragma: no cover - compiled
    """Horner of the degree-10 polynomial c[i, 0] + c[i, 1] v + ... (unrolled)."""
    r = c[i, 10]
    r = c[i, 9] + v * r
    r = c[i, 8] + v * r
    r = c[i, 7] + v * r
    r = c[i, 6] + v * r
    r = c[i, 5] + v * r
    r = c[i, 4] + v * r
    r = c[i, 3] + v * r
    r = c[i, 2] + v * r
    r = c[i, 1] + v * r
    return c[i, 0] + v * r


@njit(inline="always", fastmath=True)
def _centred_sum(sq, wq, ai, bi, tlrow, krow, rho, wrad, nj, cphi, sphi, wphi):  # pragma: no cover - compiled
    """Sums of the integrand over a centred product rule: radial nodes j < nj, angles m."""
    fx = 0.0
    mn = 0.0
    diss = 0.0
    for m in range(cphi.shape[0]):
        ac = ai * cphi[m]
        bs = bi * sphi[m]
        fxm = 0.0
        mnm = 0.0
        dm = 0.0
        for j in range(nj):
            x = ac * rho[j]
            y = bs * rho[j]
            vx = sq - wq * y
            vy = wq * x
            sp = math.sqrt(vx * vx + vy * vy)
            tau = tlrow[j] * _one_minus_exp_neg(krow[j] * sp)
            dm += tau * sp * wrad[j]
            # tau / sp is finite as sp -> 0 (Newtonian limit); where sp == 0 exactly, tau == 0
            g = tau / max(sp, 1e-300) * wrad[j]
            fxm += g * vx
            mnm += g * (x * vy - y * vx)
        fx += wphi[m] * fxm
        mn += wphi[m] * mnm
        diss += wphi[m] * dm
    return fx, mn, diss


@njit(inline="always", fastmath=True)
def _rays_sum(sq, wq, ai, bi, pole, sgn, rc, rsn, rw, ti, wi, split, fit_centre, fit_half, lnk_c, lnk_mid, tl_c, i,
              scratch):  # pragma: no cover - compiled
    """Sums over the rays from the pole (0, pole) to the circle rho = split (both halves).

    ``lnk_mid`` holds, per geometry, the middle of ln k over the inner disc (row 0), the
    scale 2^-m (row 1) and m (row 2) of the range reduction of exp (see ``_pole_fits``).
    """
    # node positions and weights first (scratch rows), then the integrand over the flat nodes
    nt = ti.shape[0]
    nr = rc.shape[0]
    for r in range(nr):
        c = rc[r]
        s = sgn * rsn[r]
        ds = math.sqrt(split * split - pole * pole * c * c) - pole * s
        for jt in range(nt):
            d = ds * ti[jt]
            node = r * nt + jt
            scratch[0, node] = d * c
            scratch[1, node] = pole + d * s
            scratch[2, node] = 2.0 * rw[r] * wi[jt] * ds * d  # the half x > 0, doubled
    kmid = math.exp(lnk_mid[0, i])
    mid = lnk_mid[0, i]
    lnk_scale = lnk_mid[1, i]
    n_nodes = nr * nt
    for node in range(n_nodes):  # the fields at the nodes (rows 3, 4: exp of the reduced ln k, tau_L)
        xi = scratch[0, node]
        eta = scratch[1, node]
        v = (math.sqrt(max(1.0 - xi * xi - eta * eta, 0.0)) - fit_centre) / fit_half
        scratch[3, node] = _exp_bounded((_poly10(lnk_c, i, v) - mid) * lnk_scale)
        scratch[4, node] = _poly10(tl_c, i, v)
    for _ in range(int(lnk_mid[2, i])):  # exp(y) = exp(y / 2^m)^(2^m), only where ln k spans > +-10
        for node in range(n_nodes):
            scratch[3, node] *= scratch[3, node]
    fx = 0.0
    mn = 0.0
    diss = 0.0
    for node in range(n_nodes):
        wgt = scratch[2, node]
        kk = scratch[3, node] * kmid
        tli = scratch[4, node]
        x = ai * scratch[0, node]
        y = bi * scratch[1, node]
        vx = sq - wq * y
        vy = wq * x
        sp = math.sqrt(vx * vx + vy * vy)
        tau = tli * _one_minus_exp_neg(kk * sp)
        diss += tau * sp * wgt
        g = tau / max(sp, 1e-300) * wgt
        fx += g * vx
        mn += g * (x * vy - y * vx)
    return fx, mn, diss


@njit(fastmath=True)
def _pole_state(sq, wq, ai, bi, pole, sgn, tlrow, krow, rho, wrad, cphi, sphi, wphi, n_outer, rc, rsn, rw, ti, wi, split,
                fit_centre, fit_half, lnk_c, lnk_mid, tl_c, i, scratch):  # pragma: no cover - compiled
    """Pole well inside: rays in the inner disc, the centred rule's nodes in the outer ring."""
    fx, mn, diss = _centred_sum(sq, wq, ai, bi, tlrow, krow, rho, wrad, n_outer, cphi, sphi, wphi)
    fr, mr, dr = _rays_sum(sq, wq, ai, bi, pole, sgn, rc, rsn, rw, ti, wi, split, fit_centre, fit_half, lnk_c,
                           lnk_mid, tl_c, i, scratch)
    return fx + fr, mn + mr, diss + dr


@njit(fastmath=True)
def _centred_state(sq, wq, ai, bi, tlrow, krow, rho, wrad, cphi, sphi, wphi):  # pragma: no cover - compiled
    """A centred product rule over all its radial nodes (one compiled copy per call site)."""
    return _centred_sum(sq, wq, ai, bi, tlrow, krow, rho, wrad, rho.shape[0], cphi, sphi, wphi)


@njit(inline="always")
def _blend(apole, lo, hi, half):  # pragma: no cover - compiled
    """Rules A = j - 1 and B = j of the pole distance and the weight of B (PoleRule.blend)."""
    j = 0
    n = hi.shape[0]
    while j < n and not apole < hi[j]:
        j += 1
    if j == n:
        return j - 1, j, 0.0
    t = min(max((apole - lo[j]) / (2.0 * half[j]), 0.0), 1.0)
    return j - 1, j, t * t * (3.0 - 2.0 * t)


# The loop bodies below (the same text in both: keep them identical) dispatch each state to its
# rule, or inside a blending band to its two rules (PoleRule.blend); the rules are separate
# compiled functions with few arguments (a call with the ~40 arrays of the whole kernel costs
# more than a far-class state's integral, and a shared inlined body with the arrays in tuples
# measured 25 % slower).
@njit(cache=True, fastmath=True)
def _adapted_serial(rows, a, b, tl, k, grid_fields, s0, w, rho, wrad, cphi, sphi, wphi, n_outer, rc, rsn, rw, ti,
                    wi, split, blend_lo, blend_hi, blend_half, fit_centre, fit_half, lnk_c, lnk_mid, tl_c, grho, gw, ec,
                    es, ew, fc, fs, fw, first, weights, h, out):  # pragma: no cover - compiled
    table_tl, table_ln_eta, tlg, kg, ready = grid_fields
    scratch = np.empty((5, rc.shape[0] * ti.shape[0]))
    esin = np.empty(es.shape[0])
    for q in range(rows.shape[0]):
        i = rows[q]
        sq = s0[q]
        wq = w[q]
        ai = a[i]
        bi = b[i]
        pole = sq / (wq * bi) if wq != 0.0 else math.inf
        sgn = math.copysign(1.0, pole)  # -0.0 too: w -> -w at s0 = 0 mirrors the rule exactly
        rule_a, rule_b, lam = _blend(abs(pole), blend_lo, blend_hi, blend_half)
        fx = 0.0
        mn = 0.0
        diss = 0.0
        for side in range(2):  # rule A, then rule B inside a blending band (lam > 0): (1 - lam) I_A + lam I_B
            if side == 1 and lam <= 0.0:
                break
            rule = rule_a if side == 0 else rule_b
            wgt = 1.0 - lam if side == 0 else lam
            if rule < 0:  # rays in the inner disc, the centred rule's nodes in the outer ring
                f, m, d = _pole_state(sq, wq, ai, bi, pole, sgn, tl[i], k[i], rho, wrad, cphi, sphi, wphi, n_outer, rc, rsn,
                                      rw, ti, wi, split, fit_centre, fit_half, lnk_c, lnk_mid, tl_c, i, scratch)
            elif rule < grho.shape[0]:  # the near-edge split, one-sided angles towards the pole
                if ready[i, rule] == 0:  # this geometry's fields at this split, on first use
                    _fill_split(i, rule, grho.shape[1], table_tl, table_ln_eta, h, first, weights, tlg, kg)
                    ready[i, rule] = 1
                for mm in range(es.shape[0]):
                    esin[mm] = sgn * es[mm]
                f, m, d = _centred_state(sq, wq, ai, bi, tlg[i, rule], kg[i, rule], grho[rule], gw[rule], ec, esin, ew)
            else:  # pole well outside: fewer angles
                f, m, d = _centred_state(sq, wq, ai, bi, tl[i], k[i], rho, wrad, fc, fs, fw)
            fx += wgt * f
            mn += wgt * m
            diss += wgt * d
        area = ai * bi
        out[0, q] = fx * area
        out[1, q] = 0.0  # odd in x: zero by the mirror symmetry of the half-domain rules
        out[2, q] = mn * area
        out[3, q] = diss * area


@njit(cache=True, fastmath=True, parallel=True)
def _adapted_parallel(rows, a, b, tl, k, grid_fields, s0, w, rho, wrad, cphi, sphi, wphi, n_outer, rc, rsn, rw, ti,
                      wi, split, blend_lo, blend_hi, blend_half, fit_centre, fit_half, lnk_c, lnk_mid, tl_c, grho, gw,
                      ec, es, ew, fc, fs, fw, first, weights, h, out):  # pragma: no cover - compiled
    # two threads may fill the same (geometry, split) at once: they write the same values
    table_tl, table_ln_eta, tlg, kg, ready = grid_fields
    for q in prange(rows.shape[0]):
        scratch = np.empty((5, rc.shape[0] * ti.shape[0]))
        esin = np.empty(es.shape[0])
        i = rows[q]
        sq = s0[q]
        wq = w[q]
        ai = a[i]
        bi = b[i]
        pole = sq / (wq * bi) if wq != 0.0 else math.inf
        sgn = math.copysign(1.0, pole)  # -0.0 too: w -> -w at s0 = 0 mirrors the rule exactly
        rule_a, rule_b, lam = _blend(abs(pole), blend_lo, blend_hi, blend_half)
        fx = 0.0
        mn = 0.0
        diss = 0.0
        for side in range(2):  # rule A, then rule B inside a blending band (lam > 0): (1 - lam) I_A + lam I_B
            if side == 1 and lam <= 0.0:
                break
            rule = rule_a if side == 0 else rule_b
            wgt = 1.0 - lam if side == 0 else lam
            if rule < 0:  # rays in the inner disc, the centred rule's nodes in the outer ring
                f, m, d = _pole_state(sq, wq, ai, bi, pole, sgn, tl[i], k[i], rho, wrad, cphi, sphi, wphi, n_outer, rc, rsn,
                                      rw, ti, wi, split, fit_centre, fit_half, lnk_c, lnk_mid, tl_c, i, scratch)
            elif rule < grho.shape[0]:  # the near-edge split, one-sided angles towards the pole
                if ready[i, rule] == 0:  # this geometry's fields at this split, on first use
                    _fill_split(i, rule, grho.shape[1], table_tl, table_ln_eta, h, first, weights, tlg, kg)
                    ready[i, rule] = 1
                for mm in range(es.shape[0]):
                    esin[mm] = sgn * es[mm]
                f, m, d = _centred_state(sq, wq, ai, bi, tlg[i, rule], kg[i, rule], grho[rule], gw[rule], ec, esin, ew)
            else:  # pole well outside: fewer angles
                f, m, d = _centred_state(sq, wq, ai, bi, tl[i], k[i], rho, wrad, fc, fs, fw)
            fx += wgt * f
            mn += wgt * m
            diss += wgt * d
        area = ai * bi
        out[0, q] = fx * area
        out[1, q] = 0.0  # odd in x: zero by the mirror symmetry of the half-domain rules
        out[2, q] = mn * area
        out[3, q] = diss * area


def _rule_arguments(quadrature):
    """The kernel's arguments that depend only on the rule (built once per rule, see below)."""
    half = quadrature.cos_angle > 0.0
    if 2 * np.count_nonzero(half) != quadrature.n_angular:
        raise ValueError("the angular rule must pair its nodes under x -> -x")
    pr = quadrature.pole
    _, rho, wr = quadrature.fixed_radial_rule()
    main = (np.ascontiguousarray(rho), np.ascontiguousarray(wr / quadrature.angle_weight),
            np.ascontiguousarray(quadrature.cos_angle[half]), np.ascontiguousarray(quadrature.sin_angle[half]),
            np.ascontiguousarray(2.0 * quadrature.angle_weight * quadrature.angle_factor[half]), quadrature.n_radial // 2,
            np.asarray(pr.ray_cos), np.asarray(pr.ray_sin), np.asarray(pr.ray_weight), np.asarray(pr.inner_t),
            np.asarray(pr.inner_w), float(quadrature.split_radius), pr.switch_at - pr.switch_half_width,
            pr.switch_at + pr.switch_half_width, np.asarray(pr.switch_half_width))
    edge = (np.ascontiguousarray(pr.grid_rho),
            np.ascontiguousarray(pr.grid_weight), np.asarray(pr.edge_cos), np.asarray(pr.edge_sin),
            2.0 * np.asarray(pr.edge_weight), np.asarray(pr.far_cos), np.asarray(pr.far_sin),
            2.0 * np.asarray(pr.far_weight), np.asarray(pr.grid_piece, dtype=np.int64), np.ascontiguousarray(pr.grid_interp))
    return main, edge


#: Kernel arguments per rule (rules are cached by toroidal.contact.quadrature.disc_quadrature).
_RULE_ARGUMENTS: dict = {}


def pole_integrals_compiled(rows, a, b, tl, k, s0, w, quadrature, grid_fields, fits, h, parallel=False) -> np.ndarray:
    """Compiled kernel of prepared contacts with the spin-pole adapted rule; returns shape (4, n).

    ``grid_fields`` = (table_tl, table_ln_eta, tl, k, ready): the near-edge rules' field table
    and their fields at the nodes, filled here on first use; ``fits`` = (fit_centre, fit_half,
    lnk_coef, lnk_mid, tl_coef) of the inner disc; ``h`` the film thickness of each geometry
    [m]; as built by :func:`toroidal.contact.traction.prepare_ellipse`.
    """
    key = id(quadrature)
    cached = _RULE_ARGUMENTS.get(key)
    if cached is None or cached[0] is not quadrature:
        cached = _RULE_ARGUMENTS[key] = (quadrature, *_rule_arguments(quadrature))
    _, main, edge = cached
    out = np.empty((4, rows.shape[0]))
    kernel = _adapted_parallel if parallel else _adapted_serial
    fit_centre, fit_half, lnk_c, lnk_mid, tl_c = fits
    kernel(rows, a, b, tl, k, grid_fields, s0, w, *main, float(fit_centre), float(fit_half), lnk_c, lnk_mid, tl_c, *edge,
           out=out, h=h)
    return out


@njit(inline="always", fastmath=True)
def _fill_split(i, best, nr, table_tl, table_ln_eta, h, first, weights, tlg, kg):  # pragma: no cover - compiled
    """The fields of geometry i at the nodes of near-edge split ``best``, from the table."""
    npt = weights.shape[1]
    for j in range(nr):
        t = best * nr + j
        f = first[t]
        tl = 0.0
        ln_eta = 0.0
        for m in range(npt):
            tl += weights[t, m] * table_tl[i, f + m]
            ln_eta += weights[t, m] * table_ln_eta[i, f + m]
        tlg[i, best, j] = tl
        kg[i, best, j] = math.exp(ln_eta) / (h[i] * tl)
