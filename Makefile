# shipsph: `make run` sets everything up and runs the default case; `make test` runs the suite.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
OUT    ?= results/dambreak3d

.PHONY: run test test-all venv clean bench

$(BIN)/shipsph: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev,mpi]"
	touch $(BIN)/shipsph

venv: $(BIN)/shipsph

run: venv
	$(BIN)/shipsph run dambreak3d --out $(OUT) --figure

# one pytest worker per core (at most 4), tests handed out in file order and stolen by an idle worker
WORKERS := -n auto --maxprocesses 4 --dist worksteal

test: venv
	$(BIN)/python -m pytest -m "not slow" -q $(WORKERS)

test-all: venv
	$(BIN)/python -m pytest -q $(WORKERS)

bench: venv
	$(BIN)/python benchmarks/bench_dambreak3d.py

clean:
	rm -rf $(VENV) results .pytest_cache
