"""Vectorised bracketing root finder (physics-free).

A thin layer over :func:`scipy.optimize.elementwise.find_root` (Chandrupatla's
method): many independent monotone scalar equations solved at once, each element
dropping out of the evaluation set as soon as it converges.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ROOT_FATOL", "ROOT_MAXITER", "ROOT_XATOL", "RootResult", "find_roots", "find_roots_near"]

#: Absolute tolerance on the solver variable. The variators solve in a log-creep
#: variable (:func:`toroidal.variator.performance.creep_from_log`), where 1e-10 is a
#: relative creep accuracy of 1e-10: far below what the power-balance identity
#: (1e-4) and the quadrature (1e-3) can resolve.
ROOT_XATOL = 1e-10
#: Absolute tolerance on the residual (a torque coefficient of order 0.05).
ROOT_FATOL = 1e-13
#: Iteration cap; Chandrupatla on these smooth monotone residuals needs 10-30.
ROOT_MAXITER = 100


@dataclass(frozen=True)
class RootResult:
    """Result of :func:`find_roots`.

    Attributes
    ----------
    x : ndarray
        Roots (NaN where the bracket was invalid).
    converged : ndarray of bool
    iterations : ndarray of int
    function_evaluations : ndarray of int
    """

    x: np.ndarray
    converged: np.ndarray
    iterations: np.ndarray
    function_evaluations: np.ndarray


def find_roots(residual, lower, upper, *, args=(), xatol=ROOT_XATOL, fatol=ROOT_FATOL, maxiter=ROOT_MAXITER) -> RootResult:
    """Solve ``residual(x, *args) = 0`` elementwise on brackets ``[lower, upper]``.

    Parameters
    ----------
    residual : callable
        ``residual(x, *args) -> ndarray``, elementwise and monotone on the bracket.
        ``args`` are passed subset to the active elements, so index arrays work.
    lower, upper : array_like
        Bracket endpoints with residuals of opposite sign.
    args : tuple of array_like
    xatol, fatol : float
        Absolute tolerances on x and on the residual.
    maxiter : int

    Returns
    -------
    RootResult
    """
    # imported here: scipy.optimize costs ~0.3 s of a command's start-up
    from scipy.optimize import elementwise

    res = elementwise.find_root(
        residual,
        (lower, upper),
        args=args,
        tolerances={"xatol": xatol, "xrtol": 0.0, "fatol": fatol, "frtol": 0.0},
        maxiter=maxiter,
    )
    x = np.where(res.status == -1, np.nan, res.x)
    return RootResult(np.asarray(x), np.asarray(res.success), np.asarray(res.nit), np.asarray(res.nfev))


def find_roots_near(residual, guess, half_width, lower, upper, *, args=(), **tolerances) -> RootResult:
    """:func:`find_roots` on ``[guess - half_width, guess + half_width]`` first, then on
    ``[lower, upper]`` for the elements whose root lies outside the narrow bracket.

    A good guess saves the iterations spent shrinking a wide bracket; the fallback keeps
    the result identical in kind to :func:`find_roots` on the wide bracket.
    """
    lower = np.asarray(lower, dtype=float)
    upper = np.asarray(upper, dtype=float)
    guess = np.clip(guess, lower + half_width, upper - half_width)
    first = find_roots(residual, guess - half_width, guess + half_width, args=args, **tolerances)
    retry = np.flatnonzero(np.isnan(first.x))
    if retry.size == 0:
        return first
    again = find_roots(residual, lower[retry], upper[retry], args=tuple(np.asarray(a)[retry] for a in args), **tolerances)
    x, conv, nit, nfev = (np.array(v) for v in (first.x, first.converged, first.iterations, first.function_evaluations))
    x[retry], conv[retry] = again.x, again.converged
    nit[retry] += again.iterations
    nfev[retry] += again.function_evaluations
    return RootResult(x, conv, nit, nfev)
