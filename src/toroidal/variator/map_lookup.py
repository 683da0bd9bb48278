"""Scalar kernels of the efficiency-map lookup (plain Python; the KERS stepper compiles them).

A map table is a flat sequence of ``n_s * n_t * n_w`` values, index ``(i n_t + j) n_w + k``
over (ratio, torque, speed) nodes. The ratio axis is interpolated linearly (in O(1) when its
nodes are uniform, ``inv_step > 0``), the torque axis linearly in the torque (the table then
holds the loss torque, exact where the loss is affine in the torque), the speed axis linearly
in the logarithm of the speed (the callers pass ``log`` nodes and ``log`` arguments).
Arguments outside an axis are clamped to its end nodes. An axis of one node is constant (the
article's single curve has one torque and one speed node). The range table holds a torque
range per (ratio cell, speed cell) in which every cell of the torque axis is trusted
(:meth:`toroidal.variator.efficiency_map.EfficiencyMap.trusted_range`). The functions are
written for :func:`numba.njit` and for CPython alike: no numpy calls, only indexing and
arithmetic.
"""

from __future__ import annotations

import math

__all__ = ["cell_range", "efficiency_at", "locate", "trilinear"]


def locate(x, nodes, inv_step):
    """``(i, w)``: the cell ``[nodes[i], nodes[i+1]]`` holding ``x`` and the weight of ``nodes[i+1]``.

    Clamped: ``(0, 0.0)`` below the first node, ``(n-2, 1.0)`` above the last; ``(0, 0.0)``
    for one node. ``inv_step > 0`` is the inverse spacing of uniform nodes (O(1) search);
    0 means a bisection.
    """
    n = len(nodes)
    if n < 2 or math.isnan(x) or x <= nodes[0]:
        return 0, 0.0
    if x >= nodes[n - 1]:
        return n - 2, 1.0
    if inv_step > 0.0:
        i = int((x - nodes[0]) * inv_step)
        i = min(max(i, 0), n - 2)
        if x < nodes[i]:
            i -= 1
        elif x >= nodes[i + 1]:
            i += 1
    else:
        lo, hi = 0, n - 1
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if nodes[mid] <= x:
                lo = mid
            else:
                hi = mid
        i = lo
    return i, (x - nodes[i]) / (nodes[i + 1] - nodes[i])


def trilinear(table, n_t, n_w, i, a, j, b, k, c):
    """Trilinear value of a flat table in the cell (i, j, k) with weights (a, b, c) of the upper nodes.

    Nested linear interpolation (speed, then torque, then ratio), each ``x0 + w (x1 - x0)``, so
    an axis of one node (``n = 1``, weight 0) drops out exactly.
    """
    j1 = j + 1 if n_t > 1 else j
    k1 = k + 1 if n_w > 1 else k
    out0 = 0.0
    out1 = 0.0
    for di in range(2):
        base = (i + di) * n_t
        r00 = table[(base + j) * n_w + k]
        r01 = table[(base + j) * n_w + k1]
        r10 = table[(base + j1) * n_w + k]
        r11 = table[(base + j1) * n_w + k1]
        lo = r00 + c * (r01 - r00)
        hi = r10 + c * (r11 - r10)
        v = lo + b * (hi - lo)
        if di == 0:
            out0 = v
        else:
            out1 = v
    return out0 + a * (out1 - out0)


def cell_range(ranges, n_w, i, k):
    """``(low, high)`` trusted torque range of (ratio cell ``i``, speed cell ``k``) [N m].

    ``ranges`` is flat, two values per cell of the ``(n_s - 1) x max(n_w - 1, 1)`` grid. Between
    them the lookup reads only trusted cells (every corner valid, the a-posteriori check at the
    cell centre passed).
    """
    q = 2 * (i * (n_w - 1 if n_w > 1 else 1) + k)
    return ranges[q], ranges[q + 1]


def efficiency_at(table, n_t, n_w, i, a, torque, torque_nodes, k, c):
    """Efficiency in ratio cell (i, a) and speed cell (k, c) at ``torque`` [N m].

    With a torque axis the table holds the loss torque :math:`L = (1-\\nu)T` [N m], interpolated
    linearly in the torque (exact where :math:`L` is affine in :math:`T`: a constant loss where a
    preload dominates, a loss proportional to the torque at a fixed torque coefficient, and
    their sum under a cam loader); the torque is clamped to the axis and
    :math:`\\nu = 1 - L/T`. With one torque node the table is :math:`\\nu`.
    """
    if n_t == 1:
        if n_w == 1:  # the article's curve: linear in the ratio
            return table[i] + a * (table[i + 1] - table[i])
        return trilinear(table, n_t, n_w, i, a, 0, 0.0, k, c)
    t = min(max(torque, torque_nodes[0]), torque_nodes[n_t - 1])
    j, b = locate(t, torque_nodes, 0.0)
    return 1.0 - trilinear(table, n_t, n_w, i, a, j, b, k, c) / t
