"""The few statistics the experiments report: t confidence intervals, Welch's t test, the intraclass
correlation, with the Student t and F distributions from the regularised incomplete beta function.

Pure Python (no scipy): the distributions are needed only at a handful of points per table.

>>> round(t_ppf(0.975, 9), 3)
2.262
>>> lo, hi = mean_ci([1.0, 2.0, 3.0, 4.0])
>>> round(lo, 3), round(hi, 3)
(0.446, 4.554)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


def _betacf(a: float, b: float, x: float) -> float:
    """Continued fraction of the incomplete beta function (modified Lentz; Numerical Recipes 6.4)."""
    tiny, eps = 1e-300, 3e-16
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 1000):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < eps:
            break
    return h


def betainc(a: float, b: float, x: float) -> float:
    """The regularised incomplete beta function I_x(a, b), for a, b > 0 and 0 <= x <= 1."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    ln = math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log1p(-x)
    front = math.exp(ln)
    if x < (a + 1.0) / (a + b + 2.0):
        return front * _betacf(a, b, x) / a
    return 1.0 - front * _betacf(b, a, 1.0 - x) / b


def t_cdf(t: float, df: float) -> float:
    """P(T <= t) for Student's t with `df` degrees of freedom.

    The tail is I_x(df/2, 1/2) with x = df / (df + t^2); near t = 0, where x rounds to 1, it is taken from
    the complement I_{1-x}(1/2, df/2) with 1 - x = t^2 / (df + t^2) computed as such (so that the
    quantiles near the median are exact, not off by 1e-8).

    >>> t_cdf(0.0, 5), t_cdf(1e-12, 5) > 0.5
    (0.5, True)
    """
    t2 = t * t
    if t2 < df:
        tail = 0.5 - 0.5 * betainc(0.5, df / 2.0, t2 / (df + t2))
    else:
        tail = 0.5 * betainc(df / 2.0, 0.5, df / (df + t2))
    return 1.0 - tail if t > 0 else tail


def t_ppf(q: float, df: float) -> float:
    """The `q` quantile of Student's t (bisection on t_cdf; |t| < 1e4)."""
    lo, hi = -1e4, 1e4
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if t_cdf(mid, df) < q:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def f_sf(f: float, d1: float, d2: float) -> float:
    """P(F > f) for the F distribution with (d1, d2) degrees of freedom: I_x(d2/2, d1/2) with
    x = d2 / (d2 + d1 f); for small f, where x rounds to 1, 1 - I_{1-x}(d1/2, d2/2) with 1 - x computed as
    d1 f / (d2 + d1 f) (not 1 for f = 2e-16).

    >>> f_sf(0.0, 1, 2), f_sf(2.2e-16, 1, 2) < 1.0
    (1.0, True)
    """
    if f <= 0.0:
        return 1.0
    if d1 * f < d2:
        return 1.0 - betainc(d1 / 2.0, d2 / 2.0, d1 * f / (d2 + d1 * f))
    return betainc(d2 / 2.0, d1 / 2.0, d2 / (d2 + d1 * f))


def mean_ci(values: Sequence[float] | np.ndarray, level: float = 0.95) -> tuple[float, float]:
    """The t confidence interval of the mean (n - 1 degrees of freedom); (mean, mean) for n < 2."""
    v = np.asarray(values, dtype=np.float64)
    m = float(v.mean()) if v.size else math.nan
    if v.size < 2:
        return (m, m)
    half = t_ppf(0.5 + level / 2.0, v.size - 1) * float(v.std(ddof=1)) / math.sqrt(v.size)
    return (m - half, m + half)


@dataclass(frozen=True)
class Welch:
    """Welch's unequal-variance t test of mean(a) - mean(b): the difference, its CI, t, df, two-sided p."""

    diff: float
    ci95: tuple[float, float]
    t: float
    df: float
    p: float


def welch(a: Sequence[float], b: Sequence[float]) -> Welch:
    """Welch's t test of two independent samples (each of at least 2 values).

    >>> w = welch([1.0, 2.0, 3.0, 4.0], [3.0, 4.0, 5.0, 6.0])
    >>> round(w.diff, 3), round(w.p, 3)
    (-2.0, 0.071)
    """
    x, y = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    if x.size < 2 or y.size < 2:
        raise ValueError("Welch's test needs at least two values in each sample")
    vx, vy = x.var(ddof=1) / x.size, y.var(ddof=1) / y.size
    diff = float(x.mean() - y.mean())
    se = math.sqrt(vx + vy)
    if se == 0.0:
        p = 1.0 if diff == 0.0 else 0.0
        return Welch(diff, (diff, diff), math.copysign(math.inf, diff) if diff else 0.0, math.inf, p)
    df = (vx + vy) ** 2 / (vx**2 / (x.size - 1) + vy**2 / (y.size - 1))  # se > 0: not both variances 0
    t = diff / se
    p = 2.0 * (1.0 - t_cdf(abs(t), df))
    half = t_ppf(0.975, df) * se
    return Welch(diff, (diff - half, diff + half), float(t), float(df), float(max(0.0, min(1.0, p))))


@dataclass(frozen=True)
class ICC:
    """One-way random-effects intraclass correlation ICC(1) of groups of repeats, with its F test."""

    icc: float
    f: float
    p: float
    between_var: float  # variance component between groups
    within_var: float  # variance within groups (mean square within)
    groups: int
    repeats: int


def icc_oneway(groups: Sequence[Sequence[float]]) -> ICC:
    """ICC(1) = (MSB - MSW) / (MSB + (k - 1) MSW) over g groups of k repeats each (equal k), and the
    p value of F = MSB / MSW on (g - 1, g(k - 1)) degrees of freedom.

    >>> round(icc_oneway([[1.0, 1.1], [2.0, 2.1], [3.0, 3.1]]).icc, 3)
    0.995
    >>> icc_oneway([[2.0, 2.0], [2.0, 2.0]]).p  # no spread at all: no test
    nan
    """
    data = np.asarray(groups, dtype=np.float64)
    if data.ndim != 2 or data.shape[0] < 2 or data.shape[1] < 2:
        raise ValueError("the ICC needs at least two groups of at least two repeats each")
    g, k = data.shape
    grand = data.mean()
    msb = k * float(((data.mean(axis=1) - grand) ** 2).sum()) / (g - 1)
    msw = float(((data - data.mean(axis=1, keepdims=True)) ** 2).sum()) / (g * (k - 1))
    icc = (msb - msw) / (msb + (k - 1) * msw) if msb + (k - 1) * msw > 0 else 0.0
    if msw > 0:
        f = msb / msw
        p = f_sf(f, g - 1, g * (k - 1))
    else:  # no spread within groups: F is infinite (p 0) if the groups differ, undefined (nan) if all are equal
        f, p = (math.inf, 0.0) if msb > 0 else (math.nan, math.nan)
    return ICC(icc, f, p, max(0.0, (msb - msw) / k), msw, g, k)
