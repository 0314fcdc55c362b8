# colav-explain: two commands on a fresh machine.
#   make demo   venv + install, explain the paper's four trials, serve the interface on 127.0.0.1:8765
#   make test   venv + test extras + Debian's chromium, then the whole suite
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
TEST_STAMP := $(VENV)/.installed-test
# pytest processes of `make test` (pytest-xdist); CI's machine has 2 cores
TEST_WORKERS ?= 2
TRIALS := trial-1-head-on trial-2-crossing trial-3-two-head-on trial-4-crossing-give-way-and-stand-on

.PHONY: demo test lint bench chromium clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

$(STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e .
	touch $@

# axe-core (accessibility checks in the browser tests) from npm into the venv; injected by Playwright,
# never fetched at run time.
$(TEST_STAMP): pyproject.toml $(STAMP)
	$(BIN)/python -m pip install --quiet -e '.[test]'
	npm install --silent --no-audit --no-fund --prefix $(VENV)/axe axe-core@4
	touch $@

# Debian's chromium for the browser tests (Playwright drives it; no browser is downloaded).
chromium:
	@command -v chromium >/dev/null 2>&1 || [ -x /usr/bin/chromium ] || { \
	  echo "installing Debian's chromium for the browser tests"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; }

demo: $(STAMP)
	@for s in $(TRIALS); do $(BIN)/colav-explain run $$s || exit 1; echo; done
	@for s in $(TRIALS); do $(BIN)/colav-explain explain $$s || exit 1; echo; done
	$(BIN)/colav-explain serve

# The suite on $(TEST_WORKERS) processes: one group per test file, and all browser tests in one group (one chromium,
# one live server); tests/conftest.py sets the groups and fills numba's cache before the workers start.
test: $(TEST_STAMP) chromium
	$(BIN)/ruff check src tests scripts
	$(BIN)/mypy
	$(BIN)/python -m pytest -q -n $(TEST_WORKERS) --dist loadgroup

lint: $(TEST_STAMP)
	$(BIN)/ruff check src tests scripts
	$(BIN)/mypy

bench: $(STAMP)
	$(BIN)/colav-explain bench

clean:
	rm -rf $(VENV) artifacts .pytest_cache .ruff_cache .hypothesis
