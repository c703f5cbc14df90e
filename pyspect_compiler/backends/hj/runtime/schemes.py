"""One-sided spatial derivatives: first-order upwind, ENO2, WENO3, WENO5.

Every scheme takes the first differences D of a padded line (D[j] is the slope
between padded points j and j+1) and returns the left (backward-biased) and
right (forward-biased) derivatives at the n grid points. Formulas: Osher and
Fedkiw, "Level Set Methods and Dynamic Implicit Surfaces", ch. 3; Jiang and
Peng, SIAM J. Sci. Comput. 21 (2000).
"""

from __future__ import annotations

from collections.abc import Callable

import jax.numpy as jnp
from jax import lax

# Ghost cells each scheme reads on either side of the grid.
GHOSTS = {"first": 1, "eno2": 2, "weno3": 2, "weno5": 3}

# Relative WENO epsilon: scaled by the local smoothness so that it means the
# same on every grid and for any unit of V (Osher-Fedkiw 3.4 suggest scaling).
_EPS = 1e-6
_TINY = 1e-30
_THIRD, _SIXTH = 1.0 / 3.0, 1.0 / 6.0


def one_sided(scheme: str, padded, spacing: float, axis: int, n: int):
    """(left, right) derivatives along `axis` of a line padded by GHOSTS[scheme]."""
    return from_slopes(scheme, jnp.diff(padded, axis=axis) * (1.0 / spacing), axis, n)


def from_slopes(scheme: str, diffs, axis: int, n: int):
    """(left, right) derivatives from the slopes D of the padded line (Grid.slopes)."""
    width = GHOSTS[scheme]
    if scheme == "weno5":
        return _weno5(diffs, axis, n)

    def shifted(k: int):
        # D_{i+k} for all grid points i: the slope from point i+k to i+k+1.
        return lax.slice_in_dim(diffs, width + k, width + k + n, axis=axis)

    return _SCHEMES[scheme](shifted)


def _first(d: Callable):
    return d(-1), d(0)


def _eno2(d: Callable):
    back, here, ahead = d(-2), d(-1), d(0)
    curve_left, curve_mid, curve_right = here - back, ahead - here, d(1) - ahead
    left = here + 0.5 * _smaller(curve_left, curve_mid)
    right = ahead - 0.5 * _smaller(curve_mid, curve_right)
    return left, right


def _smaller(a, b):
    return jnp.where(jnp.abs(a) <= jnp.abs(b), a, b)


def _weno3(d: Callable):
    m2, m1, p0, p1 = d(-2), d(-1), d(0), d(1)
    return _weno3_side(m2, m1, p0), _weno3_side(p1, p0, m1)


def _weno3_side(v1, v2, v3):
    q0 = 1.5 * v2 - 0.5 * v1
    q1 = 0.5 * (v2 + v3)
    b0, b1 = (v2 - v1) ** 2, (v3 - v2) ** 2
    scale = _power_of_two_inverse(b0 + b1 + _TINY)
    s0, s1 = (b0 * scale + _EPS) ** 2, (b1 * scale + _EPS) ** 2
    # weights gamma_k / s_k normalised, written with one division
    w0 = s1 / (s1 + 2.0 * s0)
    return q1 + w0 * (q0 - q1)


def _weno5(diffs, axis: int, n: int):
    """WENO5 of Jiang and Peng, both sides at once.

    Each three-slope window (D_j, D_j+1, D_j+2) serves both sides: the left
    derivative at i reads windows i-3, i-2, i-1 and the right one i, i-1, i-2
    (mirrored), so the smoothness indicators and the two middle candidate
    stencils are computed once per window, not once per side.
    """
    windows = n + 3  # j = -3 .. n-1
    w0, w1, w2 = (lax.slice_in_dim(diffs, k, k + windows, axis=axis) for k in range(3))
    # _TINY in every indicator: where all three vanish (V linear) they still sum to a
    # normal number, so the scaled indicators below always sum to [1, 2)
    curvature = 13.0 / 12.0 * (w0 - 2.0 * w1 + w2) ** 2 + _TINY
    smooth_rising = curvature + 0.25 * (w0 - 4.0 * w1 + 3.0 * w2) ** 2
    smooth_middle = curvature + 0.25 * (w0 - w2) ** 2
    smooth_falling = curvature + 0.25 * (3.0 * w0 - 4.0 * w1 + w2) ** 2
    # thirds and sixths as products: XLA keeps a division by a constant (the product
    # rounds differently), and a vector division costs several products (~6% of a step)
    extrapolate_up = _THIRD * w0 - 7.0 / 6.0 * w1 + 11.0 / 6.0 * w2
    extrapolate_down = 11.0 / 6.0 * w0 - 7.0 / 6.0 * w1 + _THIRD * w2
    towards_last = _THIRD * w0 + 5.0 / 6.0 * w1 - _SIXTH * w2
    towards_middle = -_SIXTH * w0 + 5.0 / 6.0 * w1 + _THIRD * w2

    def at(arr, k: int):  # the window that starts at slope D_{i+k}
        return lax.slice_in_dim(arr, 3 + k, 3 + k + n, axis=axis)

    num_l, den_l = _weno5_weights(
        (at(extrapolate_up, -3), at(towards_middle, -2), at(towards_last, -1)),
        (at(smooth_rising, -3), at(smooth_middle, -2), at(smooth_falling, -1)))
    num_r, den_r = _weno5_weights(
        (at(extrapolate_down, 0), at(towards_last, -1), at(towards_middle, -2)),
        (at(smooth_falling, 0), at(smooth_middle, -1), at(smooth_rising, -2)))
    # One division for both sides: a division costs a step as much as a dozen products
    # (91x91 WENO5: 73 -> 71 us a step). The product cannot leave float32's range: each
    # denominator lies in [4e-14, 16] (scaled indicators that sum to [1, 2), eps 1e-6).
    both = 1.0 / (den_l * den_r)
    return num_l * den_r * both, num_r * den_l * both


def _weno5_weights(candidates, indicators):
    q0, q1, q2 = candidates
    b0, b1, b2 = indicators
    # Normalise the indicators by their sum first (to within a factor of two, by its
    # power of two), so that the product form of the weights gamma_k / (eps + b_k)^2
    # can neither overflow nor underflow float32.
    scale = _power_of_two_inverse(b0 + b1 + b2)
    s0 = (b0 * scale + _EPS) ** 2
    s1 = (b1 * scale + _EPS) ** 2
    s2 = (b2 * scale + _EPS) ** 2
    a0, a1, a2 = 0.1 * s1 * s2, 0.6 * s0 * s2, 0.3 * s0 * s1
    # (numerator, denominator): _weno5 divides, by a product with one reciprocal. XLA's
    # CPU fusion keeps a division (an "expensive" op) out of a consumer that reads its
    # value twice, as the Hamiltonian and the dissipation read each side, so the four
    # one-sided kernels of a stage were four more passes; now a stage is its slopes and
    # one kernel, and the windows the two sides share are computed once (361x361 WENO5:
    # 1.42 -> 0.90 ms a step).
    return a0 * q0 + a1 * q1 + a2 * q2, a0 + a1 + a2


def _power_of_two_inverse(x):
    """2^-e for positive normal x in [2^e, 2^(e+1)): the inverse of x to within a factor
    of two, exact, from x's exponent bits (no division: on 91x91 WENO5 the four divisions
    a point it saves were 5 % of a step). 0 for x >= 2^bias, where 2^-e is subnormal."""
    info = jnp.finfo(x.dtype)
    bias, mantissa = info.maxexp - 1, info.nmant
    ints = jnp.int32 if info.bits == 32 else jnp.int64
    exponent = lax.bitcast_convert_type(x, ints) & ((2 * bias + 1) << mantissa)
    return lax.bitcast_convert_type(jnp.asarray((2 * bias) << mantissa, ints) - exponent,
                                    x.dtype)


_SCHEMES = {"first": _first, "eno2": _eno2, "weno3": _weno3}
