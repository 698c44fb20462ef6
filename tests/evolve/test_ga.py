"""The GA's operators (statistically), its determinism, and CMA-ES behind the same ask/tell."""

from __future__ import annotations

import math

import numpy as np
import pytest

from soccerlog.errors import UserError
from soccerlog.evolve.cmaes import CMAES, CMASettings
from soccerlog.evolve.ga import (
    GASettings,
    GeneticAlgorithm,
    blend_crossover,
    mutate,
    next_generation,
    select_parent,
    selection_weights,
)


def _within(freq: np.ndarray, p: np.ndarray, n: int, z: float = 4.5) -> bool:
    return bool((np.abs(freq - p) <= z * np.sqrt(p * (1 - p) / n) + 1e-12).all())


def test_roulette_frequencies_match_shifted_fitness():
    fitness = np.array([-5.0, -1.0, 0.0, 2.0, 10.0])
    p = selection_weights(fitness)
    spread = 15.0
    expected = (fitness + 5.0 + spread / 5) / (fitness + 5.0 + spread / 5).sum()
    assert np.allclose(p, expected) and (p > 0).all()
    rng = np.random.default_rng(0)
    n = 40_000
    draws = np.array([select_parent(p, 0.0, rng) for _ in range(n)])
    assert _within(np.bincount(draws, minlength=5) / n, p, n)


def test_equal_and_negative_fitness():
    assert selection_weights(np.full(4, -3.0)).tolist() == [0.25] * 4
    p = selection_weights(np.array([-10.0, -9.0]))
    assert p[1] > p[0] > 0.0 and math.isclose(p.sum(), 1.0)
    with pytest.raises(ValueError):
        selection_weights(np.array([1.0, math.inf]))


def test_random_selection_rate_mixes_in_uniform_draws():
    p = selection_weights(np.array([0.0, 0.0, 0.0, 100.0]))
    rng = np.random.default_rng(1)
    n = 40_000
    draws = np.array([select_parent(p, 0.1, rng) for _ in range(n)])
    assert _within(np.bincount(draws, minlength=4) / n, 0.1 / 4 + 0.9 * p, n)
    always = np.array([select_parent(p, 1.0, rng) for _ in range(n)])
    assert _within(np.bincount(always, minlength=4) / n, np.full(4, 0.25), n)


def test_blend_crossover_stays_in_the_extended_box():
    rng = np.random.default_rng(2)
    a, b = np.zeros(12), np.arange(12.0)
    for _ in range(200):
        c1, c2 = blend_crossover(a, b, 0.5, rng)
        for c in (c1, c2):
            assert (c >= -0.5 * b - 1e-12).all() and (c <= 1.5 * b + 1e-12).all()


def test_mutation_rate_is_per_gene():
    rng = np.random.default_rng(3)
    x = np.zeros((5000, 12))
    y = mutate(x, 0.2, 0.4, rng)
    changed = (y != x).mean()
    assert abs(changed - 0.2) < 0.01
    assert abs(y[y != 0].std() - 0.4) < 0.02


def test_crossover_rate_decides_copies():
    rng = np.random.default_rng(4)
    pop = rng.uniform(-2, 2, (30, 12))
    fit = rng.normal(size=30)
    no_cross = next_generation(pop, fit, GASettings(crossover_rate=0.0, mutation_rate=0.0, elite=0), rng)
    assert all(any(np.array_equal(c, p) for p in pop) for c in no_cross)  # only copies of parents
    cross = next_generation(pop, fit, GASettings(crossover_rate=1.0, mutation_rate=0.0, elite=0), rng)
    assert not any(any(np.array_equal(c, p) for p in pop) for c in cross)
    s = GASettings(crossover_rate=0.9, mutation_rate=0.0, elite=0)
    copies = np.mean(
        [sum(any(np.array_equal(c, p) for p in pop) for c in next_generation(pop, fit, s, rng)) / 30 for _ in range(40)]
    )
    mix = 0.1 / 30 + 0.9 * selection_weights(fit)
    expected = 0.1 + 0.9 * np.square(mix).sum()  # copied pairs (1 - 0.9), or one parent drawn twice (BLX of a == b)
    assert abs(copies - expected) < 0.03


def test_elitism_keeps_the_best_unchanged():
    rng = np.random.default_rng(5)
    pop = rng.uniform(-2, 2, (10, 12))
    fit = np.arange(10.0)
    nxt = next_generation(pop, fit, GASettings(population=10, elite=2), rng)
    assert np.array_equal(nxt[0], pop[9]) and np.array_equal(nxt[1], pop[8]) and nxt.shape == (10, 12)


def test_ga_is_deterministic_and_initial_range_documented():
    def run(seed: int) -> np.ndarray:
        ga = GeneticAlgorithm(GASettings(population=8), np.random.default_rng(seed))
        out = []
        for _ in range(4):
            pop = ga.ask()
            out.append(pop)
            ga.tell(-np.abs(pop - 1.0).sum(axis=1))
        return np.array(out)

    a, b = run(7), run(7)
    assert np.array_equal(a, b) and not np.array_equal(a, run(8))
    assert (a[0] >= -2.0).all() and (a[0] < 2.0).all()


def test_ga_climbs_a_simple_landscape():
    ga = GeneticAlgorithm(GASettings(population=30), np.random.default_rng(0))
    target = np.linspace(-1, 1, 12)
    first = None
    for _ in range(15):
        pop = ga.ask()
        fit = -np.square(pop - target).sum(axis=1)
        first = fit.max() if first is None else first
        ga.tell(fit)
    assert fit.max() > first + 1.0


def test_bad_ga_settings():
    with pytest.raises(UserError, match="population"):
        GASettings(population=1)
    with pytest.raises(UserError, match="mutation_rate"):
        GASettings(mutation_rate=2.0)


def test_cma_is_seeded_and_deterministic_and_leaves_numpy_global_state_alone():
    def run(seed: int) -> np.ndarray:
        es = CMAES(CMASettings(population=6), np.random.default_rng(seed))
        out = []
        for _ in range(3):
            x = es.ask()
            out.append(x)
            es.tell(-np.square(x - 1.0).sum(axis=1))
        return np.array(out)

    np.random.seed(1)
    state = np.random.get_state()[1].copy()
    a = run(3)
    assert np.array_equal(np.random.get_state()[1], state)
    np.random.seed(99)
    assert np.array_equal(a, run(3)) and not np.array_equal(a, run(4))
    assert a.shape == (3, 6, 12)
