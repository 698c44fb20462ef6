"""Scoring a game: the twelve metrics, the reward built from them, and both over a run of ticks.

Pure numpy over arrays of ticks; nothing here knows of logs, processes or the command line.

- ``metrics``: the twelve team metrics, vectorised over ticks (``compute_metrics``).
- ``metrics_few_ticks``: the same numbers for a handful of ticks at a time (an environment step).
- ``reward``: weight vectors and the weights file, immediate and delayed rewards, reward variants, score rate.
- ``ticks``: metrics and rewards of a run of logged states: what the recorder and ``rescore`` share.
"""
