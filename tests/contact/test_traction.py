"""Traction integrals: closed-form limits, symmetries, the dissipation identity (tiers 1 and 3)."""

import numpy as np
import numpy.testing as npt
import pytest

from toroidal.contact.quadrature import disc_quadrature, line_quadrature
from toroidal.contact.reference import (
    newtonian_creep_force,
    newtonian_spin_moment,
    saturated_traction_coefficient,
)
from toroidal.contact.traction import BACKENDS, ellipse_integrals, line_traction
from toroidal.rheology.fluids import TABLE1_FLUID, Lubricant

A, B, P0, H = 1.25e-3, 3.37e-3, 2.27e9, 0.33e-6
FN = 2 * np.pi * A * B * P0 / 3

#: Pressure-independent viscosity (Roelands index -> 0) and a limiting stress so large
#: that the Bair–Winer law never leaves its Newtonian branch.
NEWTONIAN = Lubricant("newtonian", 0.05, 1e-12, 1e-12, 1e15, 0.0, 1.96e8, 6.31e-5)


@pytest.fixture(params=BACKENDS)
def backend(request):
    """Every kernel test runs on the compiled and on the numpy implementation."""
    return request.param


@pytest.mark.parametrize("sliding, spin", [(0.3, 0.0), (0.0, 40.0), (0.2, -25.0), (-0.01, 300.0)])
def test_newtonian_limit_closed_form(sliding, spin, backend):
    res = ellipse_integrals(A, B, P0, H, sliding, spin, NEWTONIAN, backend=backend)
    eta = NEWTONIAN.viscosity_ambient
    # The integrands are polynomials of degree 2 in (x, y): the rule integrates them exactly
    # on each radial segment, so only rounding (and the 1e-12 Roelands index) is left.
    npt.assert_allclose(res.force_x, newtonian_creep_force(eta, sliding, A, B, H), rtol=1e-9, atol=1e-12)
    npt.assert_allclose(res.spin_moment, newtonian_spin_moment(eta, spin, A, B, H), rtol=1e-9, atol=1e-15)
    npt.assert_allclose(res.force_y, 0.0, atol=1e-12 * (abs(res.force_x[0]) + 1))  # whole-ellipse rule (numpy)


def test_fully_saturated_limit_at_zero_spin(backend):
    res = ellipse_integrals(A, B, P0, H, -1e5, 0.0, TABLE1_FLUID, backend=backend)
    mu = -res.force_x / FN
    expected = saturated_traction_coefficient(TABLE1_FLUID.limiting_shear_stress_ambient, TABLE1_FLUID.limiting_shear_stress_slope, A, B, FN)
    # the rule is exact for the Hertz pressure integral (p ~ u), so the limit holds to rounding
    npt.assert_allclose(mu, expected, rtol=1e-12)


def test_traction_saturates_monotonically_towards_the_limit(backend):
    creep = np.geomspace(1e-6, 0.5, 40)
    res = ellipse_integrals(A, B, P0, H, -creep * 11.5, -0.18 * 209.4, TABLE1_FLUID, backend=backend)
    mu = -res.force_x / FN
    assert np.all(np.diff(mu) > 0)
    limit = saturated_traction_coefficient(2e7, 0.085, A, B, FN)
    assert mu[-1] < limit and mu[-1] > 0.97 * limit


@pytest.mark.parametrize("sliding", [-0.05, -0.005, 0.0, 0.02])
def test_symmetries_in_spin(sliding, backend):
    plus = ellipse_integrals(A, B, P0, H, sliding, 35.0, TABLE1_FLUID, backend=backend)
    minus = ellipse_integrals(A, B, P0, H, sliding, -35.0, TABLE1_FLUID, backend=backend)
    scale = TABLE1_FLUID.limiting_shear_stress(P0) * np.pi * A * B
    # mu even and chi odd in the spin; the rule is symmetric under y -> -y, so to rounding
    npt.assert_allclose(minus.force_x, plus.force_x, rtol=1e-12, atol=1e-12 * scale)
    npt.assert_allclose(minus.spin_moment, -plus.spin_moment, rtol=1e-12, atol=1e-15 * scale)
    # F_y = 0 by symmetry: the numpy kernel integrates the whole ellipse, so this is a real
    # check there; the compiled kernel integrates half of it and relies on the symmetry.
    npt.assert_allclose([plus.force_y, minus.force_y], 0.0, atol=1e-12 * scale)


def test_traction_odd_in_creep(backend):
    f = ellipse_integrals(A, B, P0, H, 0.03, 20.0, TABLE1_FLUID, backend=backend)
    g = ellipse_integrals(A, B, P0, H, -0.03, -20.0, TABLE1_FLUID, backend=backend)
    npt.assert_allclose([g.force_x, g.spin_moment], [-f.force_x, -f.spin_moment], rtol=1e-12)
    npt.assert_allclose(g.dissipation, f.dissipation, rtol=1e-12)


def test_dissipation_of_uniform_sliding_is_force_times_speed(backend):
    s0 = -0.04
    res = ellipse_integrals(A, B, P0, H, s0, 0.0, TABLE1_FLUID, backend=backend)
    npt.assert_allclose(res.dissipation, res.force_x * s0, rtol=1e-12)


@pytest.mark.parametrize("shape", [(), (5,), (2, 3)])
def test_kernel_broadcasts_and_batches_like_single_calls(shape, backend):
    rng = np.random.default_rng(3)
    s0 = rng.uniform(-0.2, 0.2, size=shape)
    w = rng.uniform(-60, 60, size=shape)
    batch = ellipse_integrals(A, B, P0, H, s0, w, TABLE1_FLUID, backend=backend)
    flat_s0, flat_w = np.ravel(s0), np.ravel(w)
    single = [ellipse_integrals(A, B, P0, H, a, b, TABLE1_FLUID, backend=backend).force_x[0] for a, b in zip(flat_s0, flat_w)]
    npt.assert_allclose(batch.force_x, single, rtol=1e-13)


def test_line_traction_limits():
    q = line_quadrature()
    b, h, w = 0.48e-3, 0.16e-6, 2e6
    pH = 2 * w / (np.pi * b)  # Hertz: the pressure integrates to the load per length
    # Newtonian: mu = eta dv 2 b / (h w); sign follows the sliding
    mu, diss = line_traction(b, pH, h, -0.2, w, NEWTONIAN, q)
    npt.assert_allclose(mu, -NEWTONIAN.viscosity_ambient * 0.2 * 2 * b / (h * w), rtol=1e-9)
    npt.assert_allclose(diss, abs(mu) * w * 0.2, rtol=1e-12)
    # saturated: mu = a + tau_L0 2 b / w (int p dx = w exactly for the Hertz profile)
    mu, _ = line_traction(b, pH, h, 1e5, w, TABLE1_FLUID, q)
    npt.assert_allclose(mu, 0.085 + 2e7 * 2 * b / w, rtol=1e-12)


def test_quadrature_rules_integrate_known_moments():
    q = disc_quadrature()
    u, _, wr = q.radial_rule(np.array([0.3, 0.8]))
    # area of the unit disc, and the Hertz profile integral 2 pi / 3
    npt.assert_allclose(wr.sum(axis=1) * q.n_angular, np.pi, rtol=1e-13)
    npt.assert_allclose((wr * u).sum(axis=1) * q.n_angular, 2 * np.pi / 3, rtol=1e-13)
    lq = line_quadrature()
    npt.assert_allclose(lq.weight.sum(), 2.0, rtol=1e-12)
    npt.assert_allclose(lq.weight @ lq.pressure_factor, np.pi / 2, rtol=1e-13)


def test_compiled_and_numpy_kernels_agree():
    rng = np.random.default_rng(7)
    n = 500
    args = (
        rng.uniform(0.5e-3, 2e-3, n), rng.uniform(0.5e-3, 4e-3, n), rng.uniform(0.5e9, 3.5e9, n),
        rng.uniform(0.1e-6, 0.5e-6, n), rng.uniform(-0.5, 0.5, n), rng.uniform(-300, 300, n),
    )
    a = ellipse_integrals(*args, TABLE1_FLUID, backend="numba")
    b = ellipse_integrals(*args, TABLE1_FLUID, backend="numpy")
    scale = np.abs(b.force_x) + np.abs(b.force_y) + 1.0
    # same nodes, same operations up to summation order: agreement to rounding
    np.testing.assert_allclose(a.force_x, b.force_x, rtol=1e-11, atol=1e-11 * scale.max())
    np.testing.assert_allclose(a.spin_moment, b.spin_moment, rtol=1e-11, atol=1e-14)
    np.testing.assert_allclose(a.dissipation, b.dissipation, rtol=1e-11)


@pytest.mark.parametrize("order", [(48, 32, 0.8, "uniform", "pole"), (48, 32, 0.8, "uniform"), (32, 24, 0.7, "gauss"), (24, 16, None, "uniform"), (24, 16, None, "gauss")])
def test_compiled_and_numpy_kernels_agree_on_every_kind_of_rule(order):
    rng = np.random.default_rng(11)
    n = 200
    args = (
        rng.uniform(0.5e-3, 2e-3, n), rng.uniform(0.5e-3, 4e-3, n), rng.uniform(0.5e9, 3.5e9, n),
        rng.uniform(0.1e-6, 0.5e-6, n), rng.uniform(-0.5, 0.5, n), rng.uniform(-300, 300, n),
    )
    q = disc_quadrature(*order)
    a = ellipse_integrals(*args, TABLE1_FLUID, q, backend="numba")
    b = ellipse_integrals(*args, TABLE1_FLUID, q, backend="numpy")
    scale = TABLE1_FLUID.limiting_shear_stress(args[2]) * np.pi * args[0] * args[1]
    # same nodes and weights, summation order and the polynomial expm1 of the compiled kernel
    # (1e-15 relative) differ: agreement to rounding on the capacity scale
    np.testing.assert_allclose(a.force_x, b.force_x, rtol=0, atol=1e-12 * scale.max())
    np.testing.assert_allclose(a.spin_moment, b.spin_moment, rtol=0, atol=1e-12 * (scale * args[1]).max())
    np.testing.assert_allclose(a.dissipation, b.dissipation, rtol=1e-11)
    np.testing.assert_allclose(b.force_y, 0.0, atol=1e-12 * scale.max())


def test_prepared_contacts_equal_direct_calls_and_select_rows(backend):
    # the fields evaluated once per geometry give the same integrals as a direct call, for
    # any selection and repetition of the prepared contacts (as in the creep iterations)
    from toroidal.contact.traction import prepare_ellipse

    a, b = np.array([1.2e-3, 0.9e-3, 1.6e-3]), np.array([3.4e-3, 3.6e-3, 1.8e-3])
    p, h = np.array([2.3e9, 2.9e9, 3.3e9]), np.array([0.33e-6, 0.27e-6, 0.23e-6])
    prepared = prepare_ellipse(a, b, p, h, TABLE1_FLUID, backend=backend)
    idx = np.array([2, 0, 0, 1])
    s0, w = np.array([-0.05, 0.01, -0.2, 0.003]), np.array([-37.0, 20.0, 0.0, -27.0])
    got = prepared.integrals(s0, w, idx)
    want = ellipse_integrals(a[idx], b[idx], p[idx], h[idx], s0, w, TABLE1_FLUID, backend=backend)
    npt.assert_allclose([got.force_x, got.spin_moment, got.dissipation],
                        [want.force_x, want.spin_moment, want.dissipation], rtol=1e-13)
    # a rule split at the spin pole keeps only the inputs and gives the direct result too
    pole = disc_quadrature(24, 16, None)
    got = prepare_ellipse(a, b, p, h, TABLE1_FLUID, pole, backend=backend).integrals(s0, w, idx)
    want = ellipse_integrals(a[idx], b[idx], p[idx], h[idx], s0, w, TABLE1_FLUID, pole, backend=backend)
    npt.assert_allclose(got.force_x, want.force_x, rtol=1e-13)


def test_polynomial_one_minus_exp_is_accurate_to_rounding():
    from numba import njit

    from toroidal.contact.traction_numba import _one_minus_exp_neg

    @njit
    def evaluate(x):
        out = np.empty_like(x)
        for i in range(x.size):
            out[i] = _one_minus_exp_neg(x[i])
        return out

    x = np.concatenate([np.geomspace(1e-30, 1e3, 20001), [0.0]])
    got = evaluate(x)
    # Taylor remainder < 2e-14 relative before the doublings; measured 7.7e-16
    npt.assert_allclose(got[:-1], -np.expm1(-x[:-1]), rtol=5e-15)
    assert got[-1] == 0.0


def test_gauss_angular_rule_integrates_known_moments():
    q = disc_quadrature(32, 24, 0.8, "gauss")
    _, rho, wr = q.fixed_radial_rule()
    area = (wr[:, None] * q.angle_factor).sum()
    npt.assert_allclose(area, np.pi, rtol=1e-13)
    # the second moment of x over the unit disc, pi / 4: polynomial in cos(phi), exact
    npt.assert_allclose((wr[:, None] * rho[:, None] ** 2 * q.cos_angle**2 * q.angle_factor).sum(), np.pi / 4, rtol=1e-13)


def test_exp_bounded_is_accurate_to_rounding():
    from numba import njit

    from toroidal.contact.traction_numba import _exp_bounded

    @njit
    def evaluate(x):
        out = np.empty_like(x)
        for i in range(x.size):
            out[i] = _exp_bounded(x[i])
        return out

    x = np.linspace(-40.0, 40.0, 8001)
    got = evaluate(x)
    # 1 + expm1(y): absolute accuracy ~1e-16 below y = 0, so relative 1e-16 e^{|y|}; the kernel
    # uses it at |y| <= ~7 (ln(eta / (h tau_L)) about its middle over the inner disc), where
    # that is < 2e-13; above 0 the Taylor remainder (2e-14 at |y/64| <= 0.625) amplified by
    # the doublings (64x at y = 40)
    use = np.abs(x) <= 10.0
    npt.assert_allclose(got[use], np.exp(x[use]), rtol=5e-12)
    npt.assert_allclose(got[x > 0], np.exp(x[x > 0]), rtol=1e-12)  # measured 5.7e-13 at y = 40
    npt.assert_allclose(got[x < 0], np.exp(x[x < 0]), rtol=0, atol=5e-16)


@pytest.mark.parametrize("pole", [0.0, 0.3, -0.6])
def test_pole_rule_integrates_known_moments_of_the_inner_disc(pole):
    # rays from the pole (0, q) to the circle rho_s: the half disc's area pi rho_s^2 / 2 and
    # its second moment of y, pi rho_s^4 / 8 (polynomials along each ray: exact to rounding
    # up to the angular rule's accuracy for the smooth ray length)
    q = disc_quadrature(48, 32, 0.8, "uniform", "pole")
    pr, rs = q.pole, q.split_radius
    s = np.copysign(1.0, pole) * pr.ray_sin[:, None]
    c = pr.ray_cos[:, None]
    ds = np.sqrt(rs**2 - pole**2 * c**2) - pole * s
    d = ds * pr.inner_t
    w = pr.ray_weight[:, None] * pr.inner_w * ds * d
    eta = pole + d * s
    npt.assert_allclose(w.sum(), np.pi * rs**2 / 2, rtol=1e-6)
    npt.assert_allclose((w * eta**2).sum(), np.pi * rs**4 / 8, rtol=1e-6)


def test_parallel_adapted_kernel_equals_the_serial_one(monkeypatch):
    # the opt-in threads run the same per-state rules (and fill the lazy near-edge fields)
    from toroidal.contact import traction
    from toroidal.contact.quadrature import DEFAULT_DISC_ORDER
    from toroidal.contact.traction import prepare_ellipse, set_parallel_kernel

    rng = np.random.default_rng(5)
    n = 300
    geometry = (rng.uniform(0.9e-3, 1.8e-3, n), rng.uniform(1.7e-3, 3.6e-3, n), rng.uniform(2.2e9, 3.3e9, n),
                rng.uniform(0.22e-6, 0.34e-6, n))
    s0, w = -rng.uniform(0.0, 0.5, n), rng.uniform(-200.0, 200.0, n)
    q = disc_quadrature(*DEFAULT_DISC_ORDER)
    serial = prepare_ellipse(*geometry, TABLE1_FLUID, q, backend="numba").integrals(s0, w)
    monkeypatch.setattr(traction, "PARALLEL_MIN_BATCH", 0)
    before = set_parallel_kernel(True)
    try:
        threads = prepare_ellipse(*geometry, TABLE1_FLUID, q, backend="numba").integrals(s0, w)
    finally:
        set_parallel_kernel(before)
    # the same operations per state: equal to rounding
    npt.assert_allclose(threads.force_x, serial.force_x, rtol=1e-13, atol=1e-13 * np.abs(serial.force_x).max())
    npt.assert_allclose(threads.spin_moment, serial.spin_moment, rtol=1e-13, atol=1e-13 * np.abs(serial.spin_moment).max())


def test_pole_rule_is_right_at_extreme_pressures():
    # Regression: the spin-pole rule's moving nodes take ln(eta / (h tau_L)) from a fit, and
    # the kernel's branch-free exp is exact only for |y| <= 40 about the fit's middle. Above
    # ~18 GPa (a user's 1 MN on a small SHTV) the span of ln k passes that and the clamped
    # exp made the traction jump with the creep (no root). The kernel now reduces the range
    # (exp(y) = exp(y / 2^m)^(2^m)); it must agree with the numpy twin (exact fields) there.
    from toroidal.contact.traction import prepare_ellipse

    rng = np.random.default_rng(5)
    n = 300
    a, b = rng.uniform(0.5e-3, 5e-3, n), rng.uniform(0.5e-3, 5e-3, n)
    p, h = rng.uniform(3e9, 30e9, n), rng.uniform(1e-9, 0.3e-6, n)
    w = rng.uniform(-300, 300, n)
    s0 = rng.uniform(-0.65, 0.65, n) * w * b  # spin pole inside the inner disc: the ray rule
    q = disc_quadrature(48, 32, 0.8, "uniform", "pole")
    idx = np.arange(n)
    got = prepare_ellipse(a, b, p, h, TABLE1_FLUID, q, backend="numba").integrals(s0, w, idx)
    want = prepare_ellipse(a, b, p, h, TABLE1_FLUID, q, backend="numpy").integrals(s0, w, idx)
    scale = TABLE1_FLUID.limiting_shear_stress(p) * np.pi * a * b
    # the same nodes; fitted fields (1e-11) and the polynomial exp (1e-13 per squaring) against
    # exact ones: agreement far below the rule's own error (1e-4 of capacity)
    np.testing.assert_allclose(got.force_x, want.force_x, rtol=0, atol=1e-9 * scale.max())
    np.testing.assert_allclose(got.spin_moment, want.spin_moment, rtol=0, atol=1e-9 * (scale * b).max())


# --------------------------------------------------------------------------- continuity in the state
#: Contact geometries of the continuity sweeps (a, b, p_max, h, spin speed): SI units.
SWEEP_GEOMETRIES = (np.array([1.2e-3, 0.9e-3, 1.6e-3]), np.array([3.4e-3, 3.6e-3, 1.8e-3]),
                    np.array([2.3e9, 2.9e9, 3.3e9]), np.array([0.33e-6, 0.27e-6, 0.23e-6]),
                    np.array([37.0, 120.0, 250.0]))


def _pole_sweep(quadrature, spin_sign=1.0, step=1e-4):
    """Integrals of the sweep |q| = 0.6 .. 1.55 (q = s0/(w b), s0 varied at fixed w) over every
    switch of the adapted rule, with their capacity scales: arrays of shape (geometry, sample)."""
    from toroidal.contact.reference import moment_capacity, traction_capacity
    from toroidal.contact.traction import prepare_ellipse

    a, b, p, h, w = SWEEP_GEOMETRIES
    q = np.arange(0.6, 1.55, step)
    prepared = prepare_ellipse(a, b, p, h, TABLE1_FLUID, quadrature, backend="numba")
    s0 = q * (w * b)[:, None]
    res = prepared.integrals(s0, spin_sign * w[:, None], np.arange(a.size)[:, None])
    shape = s0.shape
    scales = (traction_capacity(a, b, p, TABLE1_FLUID)[:, None], moment_capacity(a, b, p, TABLE1_FLUID)[:, None],
              traction_capacity(a, b, p, TABLE1_FLUID)[:, None] * np.abs(s0).max(axis=1, keepdims=True))
    return [v.reshape(shape) for v in (res.force_x, res.spin_moment, res.dissipation)], scales


def _largest_second_difference(quadrature, **kw):
    values, scales = _pole_sweep(quadrature, **kw)
    return max(float(np.max(np.abs(np.diff(v, 2, axis=1)) / s)) for v, s in zip(values, scales, strict=True))


def test_adapted_rule_is_continuous_across_its_switches():
    # Regression: the rule switched per state (pole rays / near-edge split nearest the pole /
    # far) and the integrals jumped by the rules' error difference (up to ~1e-4 of capacity)
    # at |q| = 0.7, at each midpoint of the split grid and at the far switch; a creep root on
    # a jump failed the solver's power balance. Neighbouring rules are now blended
    # (smoothstep) across each switch. On samples 1e-4 apart in |q| a smooth integral has
    # second differences ~ F'' dq^2 (measured median 3e-9 of capacity); the blend adds at
    # most 6 J / (2 d)^2 dq^2 for a jump J <= 2e-4 over a band of half-width d >= 0.0025:
    # 5e-7 (measured max 3.8e-7). A jump shows up at full size (measured 1.4e-5 to 3e-5).
    from dataclasses import replace

    from toroidal.contact.quadrature import DEFAULT_DISC_ORDER, POLE_RULE, pole_rule

    q = disc_quadrature(*DEFAULT_DISC_ORDER)
    assert _largest_second_difference(q) < 1e-6
    # the same rules switched without bands (as before): the check sees the jumps
    sharp = replace(q, pole=pole_rule(q.split_radius, {**POLE_RULE, "blend_pole": 1e-9, "blend_split": 1e-9,
                                                       "blend_far": 1e-9}))
    assert _largest_second_difference(sharp) > 1e-5


def test_blended_rule_keeps_the_mirror_symmetry_in_spin():
    # w -> -w mirrors the pole (q -> -q, the same |q| and blend weight, copysign of the rule's
    # angles): mu even and chi odd in the spin to rounding, through every band
    from toroidal.contact.quadrature import DEFAULT_DISC_ORDER

    q = disc_quadrature(*DEFAULT_DISC_ORDER)
    (fp, mp, dp), scales = _pole_sweep(q, step=5e-4)
    (fm, mm, dm), _ = _pole_sweep(q, spin_sign=-1.0, step=5e-4)
    npt.assert_allclose(fm, fp, rtol=0, atol=1e-12 * scales[0].max())
    npt.assert_allclose(mm, -mp, rtol=0, atol=1e-12 * scales[1].max())
    npt.assert_allclose(dm, dp, rtol=1e-12)


def test_compiled_and_numpy_kernels_agree_inside_the_blending_bands():
    from toroidal.contact.quadrature import DEFAULT_DISC_ORDER

    q = disc_quadrature(*DEFAULT_DISC_ORDER)
    pr = q.pole
    # three samples across each band and one each side, both signs of the pole
    offsets = np.array([-1.2, -0.6, 0.0, 0.5, 1.2])
    pole = np.concatenate([c + offsets * d for c, d in zip(pr.switch_at, pr.switch_half_width, strict=True)])
    pole = np.concatenate([pole, -pole])
    rng = np.random.default_rng(3)
    n = pole.size
    a, b = rng.uniform(0.5e-3, 2e-3, n), rng.uniform(0.5e-3, 4e-3, n)
    p, h, w = rng.uniform(0.5e9, 3.5e9, n), rng.uniform(0.1e-6, 0.5e-6, n), rng.uniform(20.0, 300.0, n)
    args = (a, b, p, h, pole * w * b, w)
    got = ellipse_integrals(*args, TABLE1_FLUID, q, backend="numba")
    want = ellipse_integrals(*args, TABLE1_FLUID, q, backend="numpy")
    scale = TABLE1_FLUID.limiting_shear_stress(p) * np.pi * a * b
    # the same rules and weights (summation order and the polynomial expm1 differ): rounding
    np.testing.assert_allclose(got.force_x, want.force_x, rtol=0, atol=1e-12 * scale.max())
    np.testing.assert_allclose(got.spin_moment, want.spin_moment, rtol=0, atol=1e-12 * (scale * b).max())
    np.testing.assert_allclose(got.dissipation, want.dissipation, rtol=1e-11)


# The operating point of the report that found the jumps: SHTV, reverse flow, the input
# contact's pole at |q| ~ 0.70 (the pole / near-edge switch).
SHTV_CASE = {"ratio": 1.5376799865493531, "torque_nm": 52.23402410237761, "load_n": 3468.636793850347,
             "speed_rpm": 1273.4925075381273}


def test_operating_point_on_a_former_rule_switch_solves():
    # Regression: the creep root sat on the jump of the integrals at |q| = 0.7, so the point
    # was flagged power_balance (error 2.3e-4). Continuous integrals: the ordinary power
    # balance of a solved point (rounding, ~1e-15).
    import math

    from toroidal.variator.clamping import input_contact_radius, load_paths
    from toroidal.variator.performance import solve_operating_point
    from toroidal.variator.presets import get_variator

    v = get_variator("shtv")
    c = SHTV_CASE
    t = c["torque_nm"] / (load_paths(v) * c["load_n"] * input_contact_radius(v, c["ratio"], True))
    op = solve_operating_point(v, c["ratio"], t, normal_load=c["load_n"], input_speed=c["speed_rpm"] * math.pi / 30,
                               reverse=True)
    assert str(op.status) == "ok"
    assert abs(float(op.power_balance_error)) < 1e-10


def test_output_creep_is_continuous_in_the_input_creep_across_a_former_switch():
    # Regression: in from-creep mode the output creep jumped by ~3e-7 at creep_in ~ 0.0053
    # (the same switch). On samples 5e-8 apart its slope lies in [1.26, 2.30] outside the
    # blending band and dips to ~1.2 inside; a jump of 3e-7 would be a slope of ~6.
    import math

    from toroidal.variator.performance import operating_point_from_input_creep
    from toroidal.variator.presets import get_variator

    c = SHTV_CASE
    step = 5e-8
    creep = np.arange(0.00522, 0.00536, step)
    op = operating_point_from_input_creep(get_variator("shtv"), c["ratio"], creep, normal_load=c["load_n"],
                                          input_speed=c["speed_rpm"] * math.pi / 30, reverse=True)
    slope = np.diff(np.asarray(op.creep_out)) / step
    assert np.all(np.asarray(op.status) == "ok")
    assert 0.5 < slope.min() and slope.max() < 3.0
