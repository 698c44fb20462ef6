"""CMA-ES from the `cma` package behind the same ask/tell interface as the GA (the paper's proposed
"Evolutionary Strategy as the optimization engine").

It starts at the centre of the GA's initial range with a step size of that range's standard deviation
(uniform [-2, 2]: mean 0, s.d. 4 / sqrt(12)), with the GA's population size. Its normal draws come from
the generator passed in (cma's ``randn`` option), never from numpy's global state, and it writes no
files. cma minimises, so it is told minus the fitness.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from soccerlog.scoring.metrics import N_METRICS


@dataclass(frozen=True)
class CMASettings:
    population: int = 30
    x0: float = 0.0
    sigma0: float = 4.0 / math.sqrt(12.0)
    dims: int = N_METRICS  # the weights of the fitness's metric set (12, or 14 for the extended set)

    def to_dict(self) -> dict[str, float | int]:
        """The settings as JSON; ``dims`` only when not the twelve (a run folder's settings from before stay)."""
        d = asdict(self)
        if self.dims == N_METRICS:
            del d["dims"]
        return d


class CMAES:
    """Ask/tell over ``cma.CMAEvolutionStrategy``; fitness is maximised."""

    def __init__(self, settings: CMASettings, rng: np.random.Generator) -> None:
        import cma

        options = {
            "popsize": settings.population,
            "seed": np.nan,  # leave numpy's global generator alone: draws come from `randn`
            "randn": lambda lam, n: rng.standard_normal((lam, n)),
            "verbose": -9,
            "verb_disp": 0,
            "verb_log": 0,
            "verb_filenameprefix": "",
        }
        self.es = cma.CMAEvolutionStrategy(np.full(settings.dims, settings.x0), settings.sigma0, options)
        self._asked: list[np.ndarray] | None = None

    def ask(self) -> np.ndarray:
        if self._asked is None:
            self._asked = self.es.ask()
        return np.array(self._asked)

    def tell(self, fitness: list[float] | np.ndarray) -> None:
        if self._asked is None:
            raise RuntimeError("tell before ask")
        f = np.asarray(fitness, dtype=np.float64)
        if f.shape != (len(self._asked),):
            raise ValueError(f"tell needs {len(self._asked)} fitness values, got {f.shape}")
        self.es.tell(self._asked, (-f).tolist())
        self._asked = None
