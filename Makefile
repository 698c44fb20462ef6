PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test lint bench clean

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e ".[dev]"
	touch $(STAMP)

# The main job on its defaults: record a full 10-minute game (sibhetero vs kechze, seed 0) to game.mcap,
# then show what the log holds and rescore it under the paper's learned weights.
demo: $(STAMP)
	rm -f game.mcap
	$(BIN)/soccerlog record
	$(BIN)/soccerlog info game.mcap
	$(BIN)/soccerlog rescore --weights sample_logs/weights/equal.json --weights sample_logs/weights/paper.json game.mcap

test: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/pytest -n 2

lint: $(STAMP)
	$(BIN)/ruff check .

bench: $(STAMP)
	$(BIN)/python bench/bench_game.py

clean:
	rm -rf $(VENV) build *.egg-info
