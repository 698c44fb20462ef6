"""`exact.hypot_arithmetic` is CPython's `math.hypot` of two floats, bit for bit, on every kind of input."""

from __future__ import annotations

import math
import random

import pytest
from hypothesis import given
from hypothesis import strategies as st

from soccerlog.sim import exact


def _same(a: float, b: float) -> bool:
    return (a == b and math.copysign(1.0, a) == math.copysign(1.0, b)) or (math.isnan(a) and math.isnan(b))


@given(st.floats(allow_nan=True, allow_infinity=True), st.floats(allow_nan=True, allow_infinity=True))
def test_any_two_floats_give_math_hypots_bits(x: float, y: float) -> None:
    assert _same(exact.hypot_arithmetic(x, y), math.hypot(x, y))


@given(st.floats(-3.0, 3.0), st.floats(-3.0, 3.0))
def test_field_sized_vectors_give_math_hypots_bits(x: float, y: float) -> None:
    assert exact.hypot_arithmetic(x, y) == math.hypot(x, y)


def test_a_hundred_thousand_drawn_vectors_of_every_scale_agree() -> None:
    rng = random.Random(26)
    for i in range(100_000):
        if i % 3 == 0:
            x, y = rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)
        elif i % 3 == 1:  # one coordinate far smaller than the other (a rim vector nearly along an axis)
            x, y = rng.uniform(-3.0, 3.0), rng.uniform(-1e-6, 1e-6)
        else:  # any exponent, subnormals included
            x, y = (
                math.ldexp(rng.random(), rng.randint(-1074, 1023)),
                math.ldexp(rng.random(), rng.randint(-1074, 1023)),
            )
        assert exact.hypot_arithmetic(x, y) == math.hypot(x, y), (x, y)


def test_the_edges_take_math_hypots_own_branches() -> None:
    tiny, huge = 5e-324, 1.7976931348623157e308
    for x, y in [(0.0, 0.0), (-0.0, 0.0), (tiny, tiny), (huge, huge), (math.inf, math.nan), (math.nan, 1.0),
                 (-math.inf, 2.0), (1.0, 0.0), (0.5, 0.5), (2.0**-1022, 0.0), (3.0, 4.0)]:  # fmt: skip
        assert _same(exact.hypot_arithmetic(x, y), math.hypot(x, y)), (x, y)


def test_hypot_is_the_arithmetic_when_compiled_and_the_math_modules_otherwise() -> None:
    assert (not hasattr(exact.hypot, "__code__")) == exact.COMPILED
    assert exact.hypot(0.06, -0.0011) == math.hypot(0.06, -0.0011)


@given(st.floats(allow_nan=True, allow_infinity=True))
def test_fmod_2pi_is_math_fmods_bits_for_any_float(x: float) -> None:
    try:
        want = math.fmod(x, exact.TWO_PI)
    except ValueError:  # an infinite x: math's domain error, raised the same way
        with pytest.raises(ValueError):
            exact.fmod_2pi_arithmetic(x)
        return
    assert _same(exact.fmod_2pi_arithmetic(x), want)


@given(st.floats(-5.0 * math.pi, 5.0 * math.pi))
def test_fmod_2pi_of_angles_a_game_sees(x: float) -> None:
    assert _same(exact.fmod_2pi_arithmetic(x), math.fmod(x, exact.TWO_PI))


def test_fmod_2pi_at_the_multiples_and_their_neighbours() -> None:
    for k in (-3, -2, -1, 0, 1, 2, 3):
        m = k * exact.TWO_PI
        for x in (m, math.nextafter(m, math.inf), math.nextafter(m, -math.inf), -m, 2.0 * m, 0.5 * m):
            assert _same(exact.fmod_2pi_arithmetic(x), math.fmod(x, exact.TWO_PI)), x
    assert _same(exact.fmod_2pi(-0.0), -0.0) and exact.fmod_2pi(7.0) == math.fmod(7.0, exact.TWO_PI)


def _order_of(h: float, r: float) -> int:
    return exact.BELOW if h < r else exact.ABOVE if h > r else exact.EQUAL if h == r else exact.UNORDERED


@given(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(allow_nan=True, allow_infinity=True),
)
def test_hypot_order_places_math_hypot_against_any_float(x: float, y: float, r: float) -> None:
    assert exact.hypot_order_arithmetic(x, y, r) == _order_of(math.hypot(x, y), r)


@given(st.floats(-3.0, 3.0), st.floats(-3.0, 3.0), st.integers(-40, 40))
def test_hypot_order_at_radii_within_a_few_units_of_the_length(x: float, y: float, k: int) -> None:
    """The radii where the plain root and the exact hypot could disagree: k units in the last place of the
    hypot away, and k * 1e-16 of it (the edge of the fast answer's margin, 1e-14, at k = 40 * 2.5)."""
    h = math.hypot(x, y)
    r = h
    for _ in range(abs(k)):
        r = math.nextafter(r, math.copysign(math.inf, k))
    for radius in (r, h * (1.0 + k * 2.5e-16)):
        assert exact.hypot_order_arithmetic(x, y, radius) == _order_of(h, radius), (x, y, radius)


def test_hypot_order_on_vectors_of_every_scale_against_radii_near_their_length() -> None:
    rng = random.Random(2626)
    for i in range(50_000):
        if i % 2:
            x, y = rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)
        else:
            x, y = (math.ldexp(rng.random(), rng.randint(-600, 600)), math.ldexp(rng.random(), rng.randint(-600, 600)))
        h = math.hypot(x, y)
        r = h * (1.0 + rng.choice((-1.0, 1.0)) * math.ldexp(1.0, -rng.randint(40, 60)))
        assert exact.hypot_order_arithmetic(x, y, r) == _order_of(h, r), (x, y, r)


def test_the_comparisons_are_math_hypots() -> None:
    for x, y, r in [(3.0, 4.0, 5.0), (0.06, 0.0, 0.1), (1.0, 1.0, 1.0), (math.nan, 0.0, 1.0), (0.0, 0.0, 0.0)]:
        h = math.hypot(x, y)
        assert exact.hypot_lt(x, y, r) == (h < r)
        assert exact.hypot_le(x, y, r) == (h <= r)
        assert exact.hypot_gt(x, y, r) == (h > r)
