"""The search over reward weights: the paper's GA and CMA-ES behind one ask/tell interface, fitness through
logs, resumable runs in a directory of logs, and the paper's experiment (Table 1 and 2) over seeds."""
