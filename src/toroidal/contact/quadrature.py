"""Fixed quadrature rules on the unit disc (elliptical contacts) and across a line contact.

The elliptical rule is polar: Gauss–Legendre in :math:`u = \\sqrt{1-\\rho^2}` (the
Hertz pressure factor :math:`p/p_{max}`), on two radial segments split at a fixed radius
(the default: the radial nodes are the same for every contact state, so the
pressure-dependent fields are evaluated once per contact geometry) or at the radius of
each state's spin pole, and the uniform (trapezoidal, offset by half a step) or a
Gauss–Legendre rule in the polar angle.  With the substitution :math:`\\rho\\,d\\rho = -u\\,du`
the Hertz square-root edge becomes a smooth polynomial factor, and the rule is exact
for :math:`\\iint p\\,dA`; the angular rule is spectrally accurate for smooth periodic
integrands and symmetric under :math:`\\xi\\to-\\xi` and :math:`\\eta\\to-\\eta`, so
odd integrands (the lateral force at zero side slip) vanish to rounding.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, replace
from functools import cached_property, lru_cache

import numpy as np

__all__ = [
    "DEFAULT_DISC_ORDER",
    "DEFAULT_LINE_ORDER",
    "POLE_RULE",
    "DiscQuadrature",
    "LineQuadrature",
    "disc_quadrature",
    "line_quadrature",
]

#: Default rule (radial points, angular points over the circle, fixed split radius, angular
#: rule, spin-pole rule): 48 x 32 centred nodes (768 evaluated by the compiled kernel), and for
#: states whose spin pole lies well inside the contact (normalised distance from the centre
#: below ``POLE_RULE["max_pole"]``) the pole rule of :class:`PoleRule` in the inner disc
#: (rho < split) with the centred rule's nodes in the outer ring. Chosen by the study of
#: docs/quadrature.md on a covering set of operating points; ``tests/contact/test_quadrature.py``
#: checks its errors.
DEFAULT_DISC_ORDER = (48, 32, 0.8, "uniform", "pole")
#: The default spin-pole adapted rule (:class:`PoleRule`, docs/quadrature.md): rays from the pole
#: (``far`` + ``near`` angles, ``inner`` points along each) where |q| < ``max_pole``; the split
#: nearest the pole with a one-sided angular rule where |q| < ``edge_max``; fewer angles beyond;
#: neighbouring rules blended across each switch (``blend_*``, half-widths of the bands in |q|).
POLE_RULE = {
    "far": 12, "near": 6, "inner": 6, "max_pole": 0.7,
    # near the edge: 40 radial nodes split at the grid radius nearest the pole, 8 + 4 angles
    "edge_max": 1.45, "edge_radial": 40, "edge_near": 8, "edge_far": 4,
    "split_grid": tuple(np.round(np.arange(0.7, 0.96, 0.025), 4)),
    # well outside: 16 uniform angles over the circle
    "far_angular": 16,
    # half-widths in |q| of the bands where two neighbouring rules are blended (smoothstep) so
    # that the integrals are continuous in the state: about max_pole, about each midpoint of
    # split_grid, about edge_max; each band lies where both its rules meet the accuracy target
    # (the far rule only from |q| ~ 1.4: docs/quadrature.md, "Continuity")
    "blend_pole": 0.01, "blend_split": 0.0025, "blend_far": 0.05,
}
#: Default order of the line-contact rule (smooth integrand in the angle variable).
DEFAULT_LINE_ORDER = 48


@dataclass(frozen=True, eq=False)
class DiscQuadrature:
    r"""Polar product rule on the unit disc with a split radial rule.

    The radial integral is split at a radius :math:`\rho_s` (fixed, or per contact state
    the radius of the spin pole, where the direction of sliding jumps) and each part
    gets ``n_radial // 2`` Gauss–Legendre points in :math:`u = \sqrt{1-\rho^2}`;
    the angle gets ``n_angular`` points (uniform, offset by half a step, or Gauss).

    Attributes
    ----------
    n_radial, n_angular : int
    segment_nodes, segment_weights : ndarray, shape (n_radial // 2,)
        Gauss–Legendre rule on [0, 1] used in each radial segment. [-]
    cos_angle, sin_angle : ndarray, shape (n_angular,)
        Direction cosines of the angular nodes. [-]
    angle_weight : float
        :math:`2\pi/n_{angular}`, the mean angular weight. [-]
    angle_factor : ndarray, shape (n_angular,)
        Angular weights over ``angle_weight``: ones for the uniform rule. [-]
    angular : {"uniform", "gauss"}
        The angular rule: uniform (offset by half a step) on the circle, or Gauss–Legendre
        on each half :math:`|\phi| < \pi/2` and its mirror image (nodes clustered
        towards the y axis, where the spin pole lies).
    split_radius : float or None
        Fixed radius of the radial split, the same for every contact state, or None to
        split at the radius of the spin pole of each state (the pressure-dependent fields
        then have to be evaluated at every state). [-]
    """

    n_radial: int
    n_angular: int
    segment_nodes: np.ndarray
    segment_weights: np.ndarray
    cos_angle: np.ndarray
    sin_angle: np.ndarray
    angle_weight: float
    angle_factor: np.ndarray
    angular: str
    split_radius: float | None = None
    pole: PoleRule | None = None

    @property
    def size(self) -> int:
        return self.n_radial * self.n_angular

    def fixed_radial_rule(self):
        r"""Radial nodes and weights of a rule with a fixed split (``split_radius`` not None).

        Returns
        -------
        u, rho, weight : ndarray, shape (n_radial,)
            As :meth:`radial_rule`, the same for every contact state, so that the
            pressure-dependent fields can be evaluated once per contact geometry.
        """
        if self.split_radius is None:
            raise ValueError("the rule splits at the spin pole: its radial nodes depend on the state")
        return self._fixed_radial

    @cached_property
    def _fixed_radial(self):
        u, rho, w = self.radial_rule(np.array([self.split_radius]))
        for arr in (u[0], rho[0], w[0]):
            arr.setflags(write=False)
        return u[0], rho[0], w[0]

    def radial_rule(self, split_radius):
        r"""Radial nodes and weights for split radii ``split_radius`` (shape (n,)).

        Returns
        -------
        u : ndarray, shape (n, n_radial)
            Pressure factor :math:`\sqrt{1-\rho^2}` at the nodes. [-]
        rho : ndarray, shape (n, n_radial)
            Radius of the nodes. [-]
        weight : ndarray, shape (n, n_radial)
            Weights of :math:`\int_0^1 f\,\rho\,d\rho = \int_0^1 f\,u\,du`, times the angular weight. [-]
        """
        u_split = np.sqrt(1.0 - np.asarray(split_radius, dtype=float) ** 2)[:, None]
        t, w = self.segment_nodes, self.segment_weights
        # outer segment (edge to split): u in [0, u_s]; inner segment: u in [u_s, 1]
        u = np.concatenate([u_split * t, u_split + (1.0 - u_split) * t], axis=1)
        du = np.concatenate([u_split * w, (1.0 - u_split) * w], axis=1)
        rho = np.sqrt(np.maximum(1.0 - u * u, 0.0))
        return u, rho, du * u * self.angle_weight


@dataclass(frozen=True, eq=False)
class PoleRule:
    r"""The spin-pole adapted rule: a choice among three rules by the pole's position.

    The sliding direction turns once around the spin pole :math:`(0, q)` (normalised
    coordinates, :math:`q = \Delta v_0/(\omega_s b)`); a polar rule centred on the contact
    converges slowly where the pole is inside or near the contact (docs/quadrature.md).
    Each contact state gets one of

    * :math:`|q| <` ``max_pole`` (pole well inside): the inner disc :math:`\rho < \rho_s`
      (the centred rule's split) on rays from the pole — the sliding direction is constant
      along each ray and the integrand smooth there — and the outer ring on the centred
      rule's fixed nodes. Rays :math:`(\xi, \eta) = (0, q) + d(\cos\vartheta,
      \sin\vartheta)`, :math:`0 < d < d_s(\vartheta)`, cover the half :math:`\xi > 0` for
      :math:`|\vartheta| < \pi/2`: Gauss–Legendre on the quarter turn facing away from the
      nearer edge (``far`` angles) and the other (``near``), and in :math:`d/d_s`.
    * ``max_pole`` :math:`\le |q| <` ``edge_max`` (pole near the edge): the centred product
      rule (``edge_radial`` radial nodes) split at the radius of ``split_grid`` nearest
      :math:`\min(|q|, \max` grid) — the kink of the integrand at the pole's radius then sits at a segment end — with a
      one-sided Gauss angular rule, ``edge_near`` nodes on the quarter turn towards the
      pole and ``edge_far`` on the other.
    * :math:`|q| \ge` ``edge_max`` (pole well outside): the centred rule with
      ``far_angular`` uniform angles over the circle (the integrand is smooth).

    Across each switch (``switch_at``: ``max_pole``, the midpoints of ``split_grid``,
    ``edge_max``) the two neighbouring rules are blended over a narrow band (:meth:`blend`),
    so that the integrals are continuous functions of the state (docs/quadrature.md, "Continuity").

    All radial nodes are fixed, so the fields are evaluated once per contact geometry,
    except on the rays of the first case, where the kernel takes them from per-geometry
    polynomial fits in :math:`u` (:func:`toroidal.contact.traction.prepare_ellipse`).

    Attributes
    ----------
    max_pole, edge_max : float
        Thresholds of :math:`|q|`. [-]
    ray_cos, ray_sin, ray_weight : ndarray
        Ray directions for :math:`q > 0` (the sine changes sign for :math:`q < 0`) and
        their Gauss weights. [-], [-], [rad]
    inner_t, inner_w : ndarray
        Gauss–Legendre rule on [0, 1] along each ray. [-]
    split_grid : ndarray, shape (K,)
        Split radii of the near-edge rule. [-]
    grid_u, grid_rho, grid_weight : ndarray, shape (K, edge_radial)
        Radial nodes of each split (as :meth:`DiscQuadrature.radial_rule`, weights of
        :math:`\int f\,u\,du` without the angular weight). [-]
    edge_cos, edge_sin, edge_weight : ndarray
        One-sided angles on the half :math:`\xi > 0` for :math:`q > 0`, weights summing to
        :math:`\pi`. [-], [-], [rad]
    far_cos, far_sin, far_weight : ndarray
        Uniform angles on the half :math:`\xi > 0`, weights summing to :math:`\pi`. [-]
    table_u : ndarray, shape (m,)
        Pressure factors at which :func:`~toroidal.contact.traction.prepare_ellipse`
        evaluates the fields exactly: 12 Chebyshev points on each of [0, 0.1], [0.1, 0.3],
        [0.3, 0.6], [0.6, 1]. [-]
    switch_at, switch_half_width : ndarray, shape (K + 1,)
        Centres and half-widths in :math:`|q|` of the blending bands. [-]
    grid_piece, grid_interp : ndarray, shapes (K * edge_radial,) and (K * edge_radial, 12)
        Piecewise Lagrange interpolation from ``table_u`` to ``grid_u`` (flattened): the
        first table point of each node's piece, and the interpolation weights of the piece's
        12 points. The fields at the near-edge rules' nodes come from the table (ln viscosity
        is analytic in u with its nearest singularity at :math:`u = -p_R/p_{max}`, so each
        piece interpolates it to ~1e-9 relative). [-]
    """

    max_pole: float
    ray_cos: np.ndarray
    ray_sin: np.ndarray
    ray_weight: np.ndarray
    inner_t: np.ndarray
    inner_w: np.ndarray
    edge_max: float
    split_grid: np.ndarray
    grid_u: np.ndarray
    grid_rho: np.ndarray
    grid_weight: np.ndarray
    edge_cos: np.ndarray
    edge_sin: np.ndarray
    edge_weight: np.ndarray
    far_cos: np.ndarray
    far_sin: np.ndarray
    far_weight: np.ndarray
    table_u: np.ndarray
    grid_piece: np.ndarray
    grid_interp: np.ndarray
    switch_at: np.ndarray = None
    switch_half_width: np.ndarray = None

    @property
    def size(self) -> int:
        return self.ray_cos.size * self.inner_t.size

    def blend(self, pole):
        r"""The rules of pole distances ``pole`` (>= 0, array) and their blending weight.

        Rule ids: -1 the rays from the pole, k = 0..K-1 the near-edge rule split at
        ``split_grid[k]``, K the rule for the pole well outside. Across each switch
        ``switch_at[j]`` (``max_pole``, the midpoints of ``split_grid``, ``edge_max``) the
        integrals are :math:`(1-\lambda) I_A + \lambda I_B` with the smoothstep
        :math:`\lambda = t^2(3 - 2t)`, :math:`t = (|q| - c_j + d_j)/(2 d_j)` clipped to [0, 1],
        over the band :math:`|\,|q| - c_j| < d_j` (``switch_half_width``): continuous and C¹
        in the state. Outside the bands :math:`\lambda = 0` and only rule A is evaluated.

        Returns
        -------
        rule_a, rule_b : ndarray of int
        weight_b : ndarray
            :math:`\lambda`. [-]
        """
        pole = np.asarray(pole, dtype=float)
        lo = self.switch_at - self.switch_half_width
        hi = self.switch_at + self.switch_half_width
        j = np.searchsorted(hi, pole, side="right")  # first switch with pole < hi
        inside = j < lo.size
        jj = np.minimum(j, lo.size - 1)
        t = np.where(inside, (pole - lo[jj]) / (2.0 * self.switch_half_width[jj]), 0.0)
        t = np.clip(t, 0.0, 1.0)
        return j - 1, j, t * t * (3.0 - 2.0 * t)

    def split_index(self, pole):
        """Index into ``split_grid`` of the near-edge rule for pole distances ``pole`` (>= 0)."""
        return np.argmin(np.abs(self.split_grid[:, None] - np.minimum(pole, self.split_grid[-1])), axis=0)


def _gauss01(n):
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (x + 1.0), 0.5 * w


def _quarter_turns(n_down, n_up):
    """Gauss angles on (-pi/2, 0) (n_down) and (0, pi/2) (n_up) with their weights."""
    angles, weights = [], []
    for sign, n in ((-1.0, n_down), (1.0, n_up)):
        g, w = _gauss01(n)
        angles.append(sign * 0.5 * np.pi * g)
        weights.append(0.5 * np.pi * w)
    return np.concatenate(angles), np.concatenate(weights)


#: Pieces of [0, 1] in u and points per piece of the exact field table of the near-edge rules.
_TABLE_PIECES = (0.0, 0.1, 0.3, 0.6, 1.0)
_TABLE_POINTS = 12


def _piecewise_interpolation(targets):
    """Table nodes (Chebyshev points per piece), and for each target the first table index of
    its piece and the interpolation weights of the piece's points."""
    k = np.arange(_TABLE_POINTS)
    x = np.cos(np.pi * (k + 0.5) / _TABLE_POINTS)  # Chebyshev points of the first kind, in (-1, 1)
    bary = (-1.0) ** k * np.sin(np.pi * (k + 0.5) / _TABLE_POINTS)  # their barycentric weights
    pieces = list(itertools.pairwise(_TABLE_PIECES))
    nodes = np.concatenate([0.5 * (lo + hi) + 0.5 * (hi - lo) * x for lo, hi in pieces])
    matrix = np.zeros((targets.size, _TABLE_POINTS))
    piece = np.clip(np.searchsorted(_TABLE_PIECES, targets, side="right") - 1, 0, len(pieces) - 1)
    for j, (lo, hi) in enumerate(pieces):
        sel = piece == j
        v = (2.0 * targets[sel] - lo - hi) / (hi - lo)
        diff = v[:, None] - x
        exact = np.isclose(diff, 0.0, atol=1e-15)
        with np.errstate(divide="ignore"):
            terms = bary / diff
        rows = terms / terms.sum(axis=1, keepdims=True)
        hit = exact.any(axis=1)
        rows[hit] = exact[hit].astype(float)
        matrix[sel] = rows
    return nodes, piece * _TABLE_POINTS, matrix


def pole_rule(split_radius: float, spec=None) -> PoleRule:
    """Build the :class:`PoleRule` of ``spec`` (default :data:`POLE_RULE`) for a centred rule split at ``split_radius``."""
    spec = dict(POLE_RULE if spec is None else spec)
    if not 0.0 < spec["max_pole"] + spec["blend_pole"] < split_radius:
        raise ValueError("max_pole + blend_pole must be in (0, split_radius): the rays need the pole inside the inner disc")
    th, wth = _quarter_turns(spec["far"], spec["near"])
    t, wt = _gauss01(spec["inner"])
    grid = np.asarray(spec["split_grid"], dtype=float)
    base = _centred_rule(spec["edge_radial"], 4, None, "uniform")
    u, rho, w = base.radial_rule(grid)
    w = w / base.angle_weight
    the, whe = _quarter_turns(spec["edge_far"], spec["edge_near"])
    nf = spec["far_angular"] // 2
    phf = (np.arange(nf) + 0.5) * (np.pi / nf) - 0.5 * np.pi  # uniform on the half, offset by half a step
    table_u, first, interp = _piecewise_interpolation(u.ravel())
    switch_at = np.concatenate([[spec["max_pole"]], 0.5 * (grid[1:] + grid[:-1]), [spec["edge_max"]]])
    switch_half = np.concatenate([[spec["blend_pole"]], np.full(grid.size - 1, spec["blend_split"]), [spec["blend_far"]]])
    lo, hi = switch_at - switch_half, switch_at + switch_half
    if not (np.all(switch_half > 0.0) and np.all(hi[:-1] <= lo[1:])):
        raise ValueError("the blending bands must be positive and disjoint")
    arrays = (np.cos(th), np.sin(th), wth, t, wt, float(spec["edge_max"]), grid, u, rho, w, np.cos(the), np.sin(the),
              whe, np.cos(phf), np.sin(phf), np.full(nf, np.pi / nf), table_u, first, interp, switch_at, switch_half)
    for arr in arrays:
        if isinstance(arr, np.ndarray):
            arr.setflags(write=False)
    return PoleRule(float(spec["max_pole"]), *arrays)


@dataclass(frozen=True, eq=False)
class LineQuadrature:
    """Nodes across a Hertz line contact, :math:`x/b_l = \\sin t`.

    Attributes
    ----------
    pressure_factor : ndarray
        :math:`\\cos t = \\sqrt{1-(x/b_l)^2}`, i.e. :math:`p/p_H`. [-]
    weight : ndarray
        ``sum(weight * f) ~ integral of f(x/b_l) over [-1, 1]``. [-]
    """

    n: int
    pressure_factor: np.ndarray
    weight: np.ndarray


def _centred_rule(n_radial, n_angular, split, angular):
    if n_radial < 4 or n_radial % 2 or n_angular < 4 or n_angular % 2:
        raise ValueError("n_radial and n_angular must be even and >= 4")
    x, w = np.polynomial.legendre.leggauss(n_radial // 2)
    t = 0.5 * (x + 1.0)
    wt = 0.5 * w
    mean = 2.0 * np.pi / n_angular
    if angular == "uniform":
        phi = (np.arange(n_angular) + 0.5) * mean
        factor = np.ones(n_angular)
    elif angular == "gauss":
        if n_angular % 4:
            raise ValueError("the Gauss angular rule needs n_angular divisible by 4")
        xa, wa = np.polynomial.legendre.leggauss(n_angular // 2)
        half = 0.5 * np.pi * xa  # |phi| < pi/2, mirrored to pi - phi
        phi = np.concatenate([half, np.pi - half])
        factor = np.concatenate([wa, wa]) * (0.5 * np.pi) / mean
    else:
        raise ValueError(f"angular must be 'uniform' or 'gauss', got {angular!r}")
    c, s = np.cos(phi), np.sin(phi)
    for arr in (t, wt, c, s, factor):
        arr.setflags(write=False)
    return DiscQuadrature(n_radial, n_angular, t, wt, c, s, mean, factor, angular, split)


@lru_cache(maxsize=32)
def disc_quadrature(
    n_radial: int = DEFAULT_DISC_ORDER[0],
    n_angular: int = DEFAULT_DISC_ORDER[1],
    split_radius: float | None = DEFAULT_DISC_ORDER[2],
    angular: str = DEFAULT_DISC_ORDER[3],
    spin_pole: str | None = None,
) -> DiscQuadrature:
    """Polar rule on the unit disc with a split radial Gauss–Legendre rule (see :class:`DiscQuadrature`).

    Parameters
    ----------
    n_radial : int
        Radial points in total (two segments of ``n_radial // 2``), even and >= 4.
    n_angular : int
        Angular points over the whole circle, even and >= 4 (the compiled kernel
        evaluates the half of them with x > 0 and doubles).
    split_radius : float or None
        Fixed split radius in (0, 1), or None to split at each state's spin pole.
    angular : {"uniform", "gauss"}
        Angular rule (see :class:`DiscQuadrature`); "gauss" needs ``n_angular % 4 == 0``.
    spin_pole : {"pole", None}
        "pole": states with the spin pole inside the inner disc use :data:`POLE_RULE` there
        (:class:`PoleRule`; needs a fixed split). None: the centred rule everywhere.

    Returns
    -------
    DiscQuadrature
    """
    if split_radius is not None and not 0.0 < split_radius < 1.0:
        raise ValueError("split_radius must be in (0, 1) or None")
    split = None if split_radius is None else float(split_radius)
    rule = _centred_rule(n_radial, n_angular, split, angular)
    if spin_pole is None:
        return rule
    if spin_pole != "pole":
        raise ValueError(f"spin_pole must be 'pole' or None, got {spin_pole!r}")
    if split is None:
        raise ValueError("the pole rule needs a fixed split_radius")
    return replace(rule, pole=pole_rule(split))



@lru_cache(maxsize=16)
def line_quadrature(n: int = DEFAULT_LINE_ORDER) -> LineQuadrature:
    """Gauss–Legendre rule in :math:`t \\in (-\\pi/2, \\pi/2)` with :math:`x/b_l = \\sin t`.

    Parameters
    ----------
    n : int
        Number of points, >= 2.

    Returns
    -------
    LineQuadrature
    """
    if n < 2:
        raise ValueError("n must be >= 2")
    x, w = np.polynomial.legendre.leggauss(n)
    t = 0.5 * np.pi * x
    c = np.cos(t)
    weight = 0.5 * np.pi * w * c
    c.setflags(write=False)
    weight.setflags(write=False)
    return LineQuadrature(n, c, weight)
