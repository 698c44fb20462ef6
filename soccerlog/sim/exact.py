"""CPython's `math.hypot` and `math.fmod(x, 2 pi)`, bit for bit, in arithmetic that mypyc compiles to C.

The simulator and the teams take 1.3 million hypotenuses a 10-minute game. From compiled code,
`math.hypot` is a call into the interpreter's math module (its two arguments and its result boxed as
Python floats); `hypot` here is the same algorithm as CPython 3.11's (`vector_norm` in
Modules/mathmodule.c: scale by a power of two, square each coordinate exactly with Dekker's split,
sum with compensation, one square root and one differential correction), so it returns the same bits
without leaving C. The scaling power of two is found by halving and doubling (exact for normal
numbers) instead of `frexp`; zero, subnormal, infinite and NaN inputs go to `math.hypot` itself.

`hypot_lt`, `hypot_le` and `hypot_gt` place `math.hypot(x, y)` against r (below, equal, above, unordered) without the
exact arithmetic when the plain `sqrt(x*x + y*y)` is far enough from r that both must fall on the same
side: the plain root is within 2.1 units of the last place of the true length (4.7e-16 of it), CPython's
hypot within one unit, and the margin is 1e-14 of r; closer than that, or out of the range where the
squares keep their precision, the exact hypot decides. The teams mostly compare lengths with radii.

`fmod_2pi` is `math.fmod(x, TWO_PI)`, which is exact (IEEE fmod has no rounding): for |x| < 4 pi it is x,
or x minus or plus 2 pi, and by Sterbenz's lemma that one subtraction is exact too; the rest goes to
`math.fmod`. The simulator wraps two angles a robot a tick.

Run as pure Python (soccerlog/core.py), `hypot` *is* `math.hypot` and `fmod_2pi` calls `math.fmod`: the
arithmetic is only faster compiled. `tests/sim/test_exact.py` checks both on every kind of input.

>>> hypot(3.0, 4.0), hypot_arithmetic(0.06, -0.0011)  == math.hypot(0.06, -0.0011)
(5.0, True)
"""

from __future__ import annotations

import math
from typing import Final

TWO_PI: Final = 2.0 * math.pi
_SPLIT: Final = 134217729.0  # Veltkamp's constant, 2**27 + 1
_SMALLEST_NORMAL: Final = 2.2250738585072014e-308
#: hypot_order_arithmetic's fast answer: r's factors outside of which the plain root and CPython's hypot agree on
#: the side, and the ranges of squared lengths and of r where the plain root keeps that accuracy (no underflow or
#: overflow)
_BELOW: Final = 1.0 - 1e-14
_ABOVE: Final = 1.0 + 1e-14
_SQUARE_MIN: Final = 1e-280
_SQUARE_MAX: Final = 1e280
_RADIUS_MIN: Final = 1e-140
_RADIUS_MAX: Final = 1e140
#: hypot_order_arithmetic's answers
BELOW: Final = -1
EQUAL: Final = 0
ABOVE: Final = 1
UNORDERED: Final = 2


def _add_product(  # noqa: PLR0917 - CPython's C step: the accumulator it returns, passed back in that order
    a: float, b: float, csum: float, frac1: float, frac2: float
) -> tuple[float, float, float]:
    """CPython's step: a * b exactly as hi + lo (Dekker: `dl_mul` over Veltkamp splits), hi added to csum with
    compensation (`dl_fast_sum`), the two low parts gathered in frac1 and frac2."""
    t = a * _SPLIT
    ahi = t - (t - a)
    alo = a - ahi
    t = b * _SPLIT
    bhi = t - (t - b)
    blo = b - bhi
    p = ahi * bhi
    q = ahi * blo + alo * bhi
    z = p + q
    zz = p - z + q + alo * blo
    s = csum + z
    return s, frac1 + zz, frac2 + ((csum - s) + z)


def hypot_arithmetic(x: float, y: float) -> float:
    """sqrt(x*x + y*y) as CPython 3.11's math.hypot computes it (the same bits)."""
    x = abs(x)
    y = abs(y)
    big = x if x > y else y
    if not (big >= _SMALLEST_NORMAL and big < math.inf):  # 0, subnormal, inf or nan: CPython's own branches
        return math.hypot(x, y)
    scale = 1.0  # 2**-e for big = m * 2**e, 0.5 <= m < 1 (frexp's exponent)
    t = big
    while t >= 1.0:
        t *= 0.5
        scale *= 0.5
    while t < 0.5:
        t *= 2.0
        scale *= 2.0
    v = x * scale  # lossless scaling
    csum, frac1, frac2 = _add_product(v, v, 1.0, 0.0, 0.0)
    v = y * scale
    csum, frac1, frac2 = _add_product(v, v, csum, frac1, frac2)
    h = math.sqrt(csum - 1.0 + (frac1 + frac2))
    csum, frac1, frac2 = _add_product(-h, h, csum, frac1, frac2)  # the residual of h * h
    r = csum - 1.0 + (frac1 + frac2)
    h += r / (2.0 * h)
    return h / scale


def _compiled() -> bool:
    return not hasattr(_compiled, "__code__")  # a compiled function is a builtin, with no Python code object


COMPILED: Final = _compiled()


def fmod_2pi_arithmetic(x: float) -> float:
    """`math.fmod(x, TWO_PI)`, the same bits (the result has the sign of x, -0.0 included).

    >>> fmod_2pi_arithmetic(-TWO_PI), fmod_2pi_arithmetic(7.0) == math.fmod(7.0, TWO_PI)
    (-0.0, True)
    """
    if -TWO_PI < x < TWO_PI:  # no multiple of 2 pi to take off (also -0.0 and 0.0, kept as they are)
        return x
    if TWO_PI <= x < 2.0 * TWO_PI:
        return x - TWO_PI  # exact: TWO_PI / 2 <= x <= 2 TWO_PI (Sterbenz); 0.0 at x = TWO_PI, as fmod
    if -2.0 * TWO_PI < x <= -TWO_PI:
        r = x + TWO_PI  # exact, as above
        return -0.0 if r == 0.0 else r  # fmod keeps the sign of x
    return math.fmod(x, TWO_PI)  # far out, infinite or NaN


def fmod_2pi(x: float) -> float:
    """`math.fmod(x, TWO_PI)`, the same bits: arithmetic when compiled, the math module's in pure Python."""
    if COMPILED:
        return fmod_2pi_arithmetic(x)
    return math.fmod(x, TWO_PI)


def hypot(x: float, y: float) -> float:
    """`math.hypot(x, y)`, the same bits: arithmetic when compiled, the math module's in pure Python."""
    if COMPILED:
        return hypot_arithmetic(x, y)
    return math.hypot(x, y)


def _order(h: float, r: float) -> int:
    return BELOW if h < r else ABOVE if h > r else EQUAL if h == r else UNORDERED


def hypot_order_arithmetic(x: float, y: float, r: float) -> int:
    """Where `math.hypot(x, y)` lies against `r`: BELOW (-1), EQUAL (0), ABOVE (1) or UNORDERED (2, a NaN); the
    plain root where it is far enough from r, the exact hypot otherwise.

    >>> [hypot_order_arithmetic(3.0, 4.0, r) for r in (6.0, 5.0, 4.0, math.nan)]
    [-1, 0, 1, 2]
    """
    s = x * x + y * y
    if _SQUARE_MIN < s < _SQUARE_MAX and _RADIUS_MIN < r < _RADIUS_MAX:
        d = math.sqrt(s)
        if d < r * _BELOW:
            return BELOW
        if d > r * _ABOVE:
            return ABOVE
    return _order(hypot_arithmetic(x, y), r)


def hypot_lt(x: float, y: float, r: float) -> bool:
    """`math.hypot(x, y) < r`, the same answer (`hypot_order_arithmetic` when compiled)."""
    if COMPILED:
        return hypot_order_arithmetic(x, y, r) == BELOW
    return math.hypot(x, y) < r


def hypot_le(x: float, y: float, r: float) -> bool:
    """`math.hypot(x, y) <= r`, the same answer."""
    if COMPILED:
        return hypot_order_arithmetic(x, y, r) <= EQUAL  # BELOW or EQUAL
    return math.hypot(x, y) <= r


def hypot_gt(x: float, y: float, r: float) -> bool:
    """`math.hypot(x, y) > r`, the same answer."""
    if COMPILED:
        return hypot_order_arithmetic(x, y, r) == ABOVE
    return math.hypot(x, y) > r
