"""Soccer games as logs, over the ``recorder`` layer: writing a game, describing, repairing and rescoring one,
and reading what a run or tournament folder holds.

- ``recording``: the game sink that scores each batch of ticks and writes it (``RecordingSink``).
- ``rescore``: a log's rewards under other weights, and a rescored copy of it.
- ``recover``: a damaged log copied as a finished one.
- ``damage``: how a damaged log is described, the same for every command.
- ``folders``: the layout of a GA run folder and of a tournament folder, and their games read from the logs.
"""
