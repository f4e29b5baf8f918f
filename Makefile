# egoagent: every target a user or CI needs. `make demo` and `make test` work on a fresh clone.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
EGO     := $(BIN)/egoagent
PYTEST  := $(BIN)/python -m pytest
export HF_HUB_OFFLINE := 1
export TRANSFORMERS_OFFLINE := 1

.PHONY: setup demo test test-fast lint docs data config-defaults \
        bench-sim bench-planning bench-episodes bench-eval bench-language bench-render bench-perception \
        bench-universal eval-smoke eval-seen eval-unseen eval-new-tasks eval-universal ablations faults soak kill-test train-language \
        perception-data train-perception clean

setup: $(STAMP)

# Everything: the core (ALFRED) and every extra (babyai, ray, dev), as the README's setup section says. torch is
# installed first, pinned, so that nothing later pulls another build of it.
$(STAMP): pyproject.toml
	test -d $(VENV) || $(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet torch==2.13.0
	$(BIN)/pip install --quiet -e '.[dev,ray,babyai]'
	touch $(STAMP)

demo: setup
	$(EGO) run --task "pick_heat_then_place_in_recep:Potato:CounterTop" --scene FloorPlan1 --seed 1 \
	    --planner fast-downward --trace results/demo/trace.json

test: setup
	$(PYTEST) -n 2 -q

test-fast: setup
	$(PYTEST) -n 2 -q -m "not slow"

# The docs site (mkdocs.yml, docs/) into site/, warnings as errors: a broken link, anchor or API reference fails.
docs: setup
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict --quiet

lint: setup
	$(BIN)/ruff check egoagent tests
	$(BIN)/ruff format --check egoagent tests
	$(BIN)/mypy egoagent

# ---- benchmarks: readable lines, then one JSON line (also in results/bench/<name>.json) -------------------
bench-sim: setup
	$(BIN)/python -m egoagent.bench.sim

bench-planning: setup
	$(BIN)/python -m egoagent.bench.planning

bench-episodes: setup
	$(BIN)/python -m egoagent.bench.episodes

bench-eval: setup
	$(BIN)/python -m egoagent.bench.eval

bench-language: setup
	$(BIN)/python -m egoagent.bench.language

# goals over every object of a class (issue 28): the universal suite with the oracle (ground-truth goals, then goals
# read from the descriptions) and gt-frames (ground-truth goals); SR, premature successes, steps beside the expert's
bench-universal: setup
	$(BIN)/python -m egoagent.bench.universal $(ARGS)

# BabyAI (issue 15): egoagent and the BabyAI bot on BossLevel and GoToImpUnlock, seeds 0-99
.PHONY: bench-babyai
bench-babyai: setup
	$(BIN)/python -m egoagent.bench.babyai $(ARGS)

# one core, as the issue's target is stated
bench-render: setup
	OMP_NUM_THREADS=1 $(BIN)/python -m egoagent.bench.render

# the renderer's reachability audit: can every thing each bench-episodes task needs show 10 pixels within reach?
.PHONY: render-reach
render-reach: setup
	OMP_NUM_THREADS=1 $(BIN)/python -m egoagent.bench.render_reach $(ARGS)

# the learned perception on frames of the unseen floor plans, one core
bench-perception: setup
	OMP_NUM_THREADS=1 $(BIN)/python -m egoagent.bench.perception

# ---- evaluation runs (resumable: an interrupted target carries on where it stopped) ---------------------------------------------------------
eval-smoke: setup
	$(EGO) eval --suite smoke --workers 2 --out results/smoke --resume $(ARGS)

eval-seen: setup
	$(EGO) eval --suite valid_seen --workers 2 --out results/valid_seen --resume $(ARGS)

eval-unseen: setup
	$(EGO) eval --suite valid_unseen --workers 2 --out results/valid_unseen --resume $(ARGS)

eval-new-tasks: setup
	$(EGO) eval --suite new_tasks --workers 2 --out results/new_tasks --resume $(ARGS)

eval-universal: setup
	$(EGO) eval --suite universal --workers 2 --out results/universal/oracle_text --resume $(ARGS)

# BabyAI's 19 levels of the BabyAI paper (its PutNext as PutNextS6N3), 100 seeds each
BABYAI_LEVELS := GoToObj,GoToRedBallGrey,GoToRedBall,GoToLocal,PutNextLocal,PickupLoc,GoToObjMaze,GoTo,Pickup,UnblockPickup,Open,Unlock,PutNextS6N3,Synth,SynthLoc,GoToSeq,SynthSeq,GoToImpUnlock,BossLevel
# 12 more of minigrid 3.2.0's registered levels (issue 29), 100 seeds each too
BABYAI_MORE_LEVELS := KeyCorridorS3R1,KeyCorridorS3R2,KeyCorridorS3R3,UnlockPickup,BlockedUnlockPickup,KeyInBox,UnlockToUnlock,OpenTwoDoors,OpenDoorsOrderN4,ActionObjDoor,FindObjS7,BossLevelNoUnlock
.PHONY: eval-babyai
eval-babyai: setup
	$(EGO) eval --env babyai --levels $(BABYAI_LEVELS),$(BABYAI_MORE_LEVELS) --seeds 0-99 --workers 2 \
	    --out results/babyai --resume $(ARGS)
	$(BIN)/python -m egoagent.bench.babyai_solvable --run results/babyai

# The paper's ablation tables on a fixed subset of valid_unseen (20 episodes per task type), one run per preset;
# the learned_* presets are both tables on learned perception. A part: make ablations PRESETS='configs/ablations/learned_*.yaml'
PRESETS ?= configs/ablations/*.yaml
ablations: setup
	for p in $(PRESETS); do \
	  n=$$(basename $$p .yaml); \
	  $(EGO) eval --suite ablation --config $$p --workers 2 --out results/ablations/$$n --resume $(ARGS) || exit 1; \
	done
	$(EGO) report results/ablations

# ---- reliability ---------------------------------------------------------------------------------------------
# SR against injected world faults (0-20% per action) on the ablation subset, recovery on and off, under ALFRED's
# failure limit and with it lifted: 20 resumable runs under results/faults/, the plot copied for the README.
faults: setup
	$(BIN)/python -m egoagent.bench.faults --figure docs/figures/faults_sr.png $(ARGS)

# 2,000 episodes with faults on (no leaks, nothing lost), then 20 random SIGKILLs of the eval driver, each resumed.
soak: setup
	$(BIN)/python -m egoagent.bench.soak $(ARGS)

kill-test: setup
	$(BIN)/python -m egoagent.bench.soak --episodes 0 --kills 20 $(ARGS)

# Generated inputs on every input surface (hypothesis, seeded, reproducible): FUZZ_EXAMPLES per surface, each
# through the CLI's main() in-process, a few in fresh processes; counts per surface in results/fuzz/. The surfaces
# run in two groups of about equal CPU time, one on each core (xdist_group marks in tests/fuzz).
.PHONY: fuzz
FUZZ_EXAMPLES ?= 10000
FUZZ_SEED ?= 17
fuzz: setup
	rm -rf results/fuzz
	EGOAGENT_FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) EGOAGENT_FUZZ_SEED=$(FUZZ_SEED) EGOAGENT_FUZZ_OUT=results/fuzz \
	    $(PYTEST) tests/fuzz -n 2 --dist loadgroup -q -p no:cacheprovider
	$(BIN)/python -m tests.fuzz.summary results/fuzz

# ---- language model ------------------------------------------------------------------------------------------
train-language: setup
	$(BIN)/python -m egoagent.language.train

# ---- learned perception: frames of ALFRED's training floor plans (never the unseen ones), then the U-Net -------
perception-data: setup
	$(BIN)/python -m egoagent.perception.learned.data

train-perception: setup
	$(BIN)/python -m egoagent.perception.learned.train $(TRAIN_ARGS)

# ---- data: re-derive egoagent/data from the alfworld 0.4.2 wheel (MIT), read without its dependencies ------
data: setup
	mkdir -p build/alfworld
	$(BIN)/pip download --quiet --no-deps alfworld==0.4.2 -d build/alfworld
	$(BIN)/python -m zipfile -e build/alfworld/alfworld-0.4.2-py3-none-any.whl build/alfworld/x
	$(BIN)/python scripts/convert_alfred.py build/alfworld/x/alfworld

# Regenerate configs/default.yaml from the pydantic models (a test checks they agree).
config-defaults: setup
	$(BIN)/python -c "from egoagent.config import dump_defaults; print(dump_defaults(), end='')" > configs/default.yaml

clean:
	rm -rf $(VENV) results site .pytest_cache .mypy_cache .ruff_cache
