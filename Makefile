# shipsph: `make run` sets everything up and runs the default case; `make test` runs the suite.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
OUT    ?= results/towing

.PHONY: run test test-all venv clean bench

$(BIN)/shipsph: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev,mpi]"
	touch $(BIN)/shipsph

venv: $(BIN)/shipsph

# the main job: a Wigley towed at Fr = 0.3 (examples/towing_quick.toml, ~10 min on 2 cores); a ship
# run ends with its wave report in $(OUT)/post (report.md, the wave field, cuts, hull profile, C_w)
run: venv
	$(BIN)/shipsph run examples/towing_quick.toml --out $(OUT) --figure

# one pytest worker per core (at most 4), tests handed out in file order and stolen by an idle worker
WORKERS := -n auto --maxprocesses 4 --dist worksteal

test: venv
	$(BIN)/python -m pytest -m "not slow" -q --durations=25 $(WORKERS)

test-all: venv
	$(BIN)/python -m pytest -q $(WORKERS)

bench: venv
	$(BIN)/python benchmarks/bench_dambreak3d.py

clean:
	rm -rf $(VENV) results .pytest_cache
