"""The paper's genetic algorithm over the twelve reward weights, as a small ask/tell core with pure operators.

One generation (``next_generation``), read top to bottom:

1. *Elitism*: the ``elite`` best individuals (1 by default) are copied unchanged into the next
   generation. They are evaluated again there (with new training seeds), so a lucky fitness draw does not
   keep an individual on top for ever: fitness is noisy.
2. *Selection*: each parent is drawn by roulette wheel on fitness shifted to be positive,
   ``w_i = f_i - min(f) + (max(f) - min(f)) / N`` (the worst keeps a small share, 1/N of the range; equal
   fitness gives equal shares); with probability ``random_selection_rate`` (0.1) a parent is drawn
   uniformly instead.
3. *Crossover*: with probability ``crossover_rate`` (0.9) two parents give two children by blend
   crossover BLX-alpha (alpha 0.5): each gene uniform in ``[lo - alpha*d, hi + alpha*d]`` with lo, hi the
   parents' genes and d = hi - lo, so children can leave the parents' range (real-valued, scale-free);
   otherwise the children are copies of the parents.
4. *Mutation*: each gene of each child, with probability ``mutation_rate`` (0.2), gets Gaussian noise of
   standard deviation ``mutation_sigma`` (0.4, a tenth of the initial range).

The initial population is uniform in ``[init_low, init_high]`` = [-2, 2] per gene: it contains equal weights
(1.0) and the scale of the paper's learned weights (|w| <= 3.7) within reach of BLX's extrapolation.
Every draw comes from the generator passed in.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from soccerlog.infra.errors import UserError
from soccerlog.scoring.metrics import N_METRICS


@dataclass(frozen=True, kw_only=True)
class GASettings:
    """The GA's settings; the defaults are the paper's where it gives them (see the module docs)."""

    population: int = 30
    crossover_rate: float = 0.9
    mutation_rate: float = 0.2
    random_selection_rate: float = 0.1
    elite: int = 1
    init_low: float = -2.0
    init_high: float = 2.0
    blend_alpha: float = 0.5
    mutation_sigma: float = 0.4
    dims: int = N_METRICS  # genes: the weights of the fitness's metric set (12, or 14 for the extended set)

    def __post_init__(self) -> None:
        if self.dims < 1:
            raise UserError(f"the GA needs at least one gene, got {self.dims}")
        if self.population < 2:
            raise UserError(f"the population must be at least 2, got {self.population}")
        if not 0 <= self.elite < self.population:
            raise UserError(f"elite must be in 0..population-1, got {self.elite}")
        for name in ("crossover_rate", "mutation_rate", "random_selection_rate"):
            v = getattr(self, name)
            if not 0.0 <= v <= 1.0:
                raise UserError(f"{name} must be in [0, 1], got {v}")
        if not (math.isfinite(self.init_low) and math.isfinite(self.init_high) and self.init_low < self.init_high):
            raise UserError("the initial range must be finite with init_low < init_high")

    def to_dict(self) -> dict[str, float | int]:
        """The settings as JSON; ``dims`` only when not the twelve (a run folder's settings from before stay)."""
        d = asdict(self)
        if self.dims == N_METRICS:
            del d["dims"]
        return d


def initial_population(
    n: int, *, low: float, high: float, rng: np.random.Generator, dims: int = N_METRICS
) -> np.ndarray:
    """``(n, dims)`` genes uniform in [low, high) (12 dims: the paper's twelve weights)."""
    return rng.uniform(low, high, (n, dims))


def selection_weights(fitness: np.ndarray) -> np.ndarray:
    """Roulette-wheel probabilities of fitness shifted to be positive (see the module docs).

    >>> selection_weights(np.array([-3.0, -1.0, 1.0])).round(3).tolist()
    [0.133, 0.333, 0.533]
    >>> selection_weights(np.array([2.0, 2.0])).tolist()
    [0.5, 0.5]
    """
    f = np.asarray(fitness, dtype=np.float64)
    if not np.isfinite(f).all():
        raise ValueError("fitness must be finite")
    spread = f.max() - f.min()
    if spread == 0.0:
        return np.full(f.shape, 1.0 / f.size)
    w = f - f.min() + spread / f.size
    probabilities: np.ndarray[Any, np.dtype[np.float64]] = w / w.sum()
    return probabilities


def select_parent(probabilities: np.ndarray, random_rate: float, rng: np.random.Generator) -> int:
    """One parent's index: uniform with probability `random_rate`, else by roulette wheel."""
    if rng.random() < random_rate:
        return int(rng.integers(probabilities.size))
    return int(rng.choice(probabilities.size, p=probabilities))


def blend_crossover(
    a: np.ndarray, b: np.ndarray, *, alpha: float, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """Two BLX-alpha children of parents `a` and `b`."""
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    d = hi - lo
    low, high = lo - alpha * d, hi + alpha * d
    return rng.uniform(low, high), rng.uniform(low, high)


def mutate(x: np.ndarray, *, rate: float, sigma: float, rng: np.random.Generator) -> np.ndarray:
    """`x` with each gene, with probability `rate`, moved by Gaussian noise of s.d. `sigma`."""
    hit = rng.random(x.shape) < rate
    noise = rng.normal(0.0, sigma, x.shape)
    return np.where(hit, x + noise, x)


def next_generation(
    population: np.ndarray, fitness: np.ndarray, s: GASettings, *, rng: np.random.Generator
) -> np.ndarray:
    """The next population from this one and its fitness (elitism, selection, crossover, mutation)."""
    n = population.shape[0]
    order = np.argsort(-np.asarray(fitness, dtype=np.float64), kind="stable")
    children = [population[i].copy() for i in order[: s.elite]]
    p = selection_weights(fitness)
    while len(children) < n:
        a = population[select_parent(p, s.random_selection_rate, rng)]
        b = population[select_parent(p, s.random_selection_rate, rng)]
        if rng.random() < s.crossover_rate:
            c1, c2 = blend_crossover(a, b, alpha=s.blend_alpha, rng=rng)
        else:
            c1, c2 = a.copy(), b.copy()
        children.append(mutate(c1, rate=s.mutation_rate, sigma=s.mutation_sigma, rng=rng))
        if len(children) < n:
            children.append(mutate(c2, rate=s.mutation_rate, sigma=s.mutation_sigma, rng=rng))
    return np.array(children)


class GeneticAlgorithm:
    """Ask/tell: ``ask()`` the population to evaluate, ``tell(fitness)`` its fitness (higher is better).

    >>> ga = GeneticAlgorithm(GASettings(population=4), np.random.default_rng(0))
    >>> pop = ga.ask(); ga.tell([1.0, 2.0, 3.0, 4.0]); ga.ask().shape
    (4, 12)
    """

    def __init__(self, settings: GASettings, rng: np.random.Generator) -> None:
        self.settings, self.rng = settings, rng
        self._population = initial_population(
            settings.population, low=settings.init_low, high=settings.init_high, rng=rng, dims=settings.dims
        )

    def ask(self) -> np.ndarray:
        return self._population.copy()

    def tell(self, fitness: list[float] | np.ndarray) -> None:
        f = np.asarray(fitness, dtype=np.float64)
        if f.shape != (self.settings.population,):
            raise ValueError(f"tell needs {self.settings.population} fitness values, got {f.shape}")
        self._population = next_generation(self._population, f, self.settings, rng=self.rng)
