# egoagent: every target a user or CI needs. `make demo` and `make test` work on a fresh clone.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
EGO     := $(BIN)/egoagent
PYTEST  := $(BIN)/python -m pytest
export HF_HUB_OFFLINE := 1
export TRANSFORMERS_OFFLINE := 1

.PHONY: setup demo test test-fast lint data config-defaults \
        bench-sim bench-planning bench-episodes bench-eval bench-language \
        eval-smoke eval-seen eval-unseen eval-new-tasks ablations train-language clean

setup: $(STAMP)

# torch is installed first, pinned, so that nothing later pulls a CUDA build (see DEVELOPERS.md).
$(STAMP): pyproject.toml
	test -d $(VENV) || $(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet torch==2.13.0
	$(BIN)/pip install --quiet -e '.[dev]'
	touch $(STAMP)

demo: setup
	$(EGO) run --task "pick_heat_then_place_in_recep:Potato:CounterTop" --scene FloorPlan1 --seed 1 \
	    --planner fast-downward --trace results/demo/trace.json

test: setup
	$(PYTEST) -n 2 -q

test-fast: setup
	$(PYTEST) -n 2 -q -m "not slow"

lint: setup
	$(BIN)/ruff check egoagent
	$(BIN)/ruff format --check egoagent
	$(BIN)/mypy egoagent

# Regenerate configs/default.yaml from the pydantic models (a test checks they agree).
config-defaults: setup
	$(BIN)/python -c "from egoagent.config import dump_defaults; print(dump_defaults(), end='')" > configs/default.yaml

clean:
	rm -rf $(VENV) results .pytest_cache .mypy_cache .ruff_cache
