# The two commands of the README's quick start. Both create .venv and install what they need.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
SCENARIO ?= scenarios/paper_three_ships.toml
FUZZ_SECONDS ?= 300

.PHONY: demo test lint bench fuzz clean chromium

$(BIN)/activate:
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip

$(VENV)/.installed: pyproject.toml | $(BIN)/activate
	$(BIN)/python -m pip install -q -e .
	touch $@

$(VENV)/.installed-test: pyproject.toml | $(BIN)/activate
	$(BIN)/python -m pip install -q -e '.[test]'
	touch $@ $(VENV)/.installed

demo: $(VENV)/.installed
	$(BIN)/usv-sitl run $(SCENARIO) --out runs/demo

lint: $(VENV)/.installed-test
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy

test: lint chromium
	$(BIN)/python -m pytest -q

# Debian's Chromium for the browser tests (Playwright drives it; no browser is ever downloaded).
# CI runs as root on a fresh machine; elsewhere, install the package once by hand.
chromium:
	@command -v chromium >/dev/null || { apt-get update -qq && \
		DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium; }

bench: $(VENV)/.installed
	$(BIN)/usv-sitl bench --json benchmarks/results/bench.json

# Coverage-guided fuzzing (atheris) of the four readers of outside input, FUZZ_SECONDS each;
# the corpus and any crash input are kept in fuzz-runs/ (tests/fuzz/campaign.py)
fuzz: $(VENV)/.installed-test
	$(BIN)/python -m tests.fuzz.campaign --seconds $(FUZZ_SECONDS) --out fuzz-runs

clean:
	rm -rf $(VENV) .mypy_cache .pytest_cache .ruff_cache runs fuzz-runs
