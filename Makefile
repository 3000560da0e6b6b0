# NOVA and the animator: `make run` starts both, `make test` is the whole gate (`make check`, then
# every test), `make check` lints, format-checks, type-checks and checks the import contracts.
# Every target bootstraps what it needs first (uv, the locked Python environment, the locked npm
# tools, Debian packages), so each works from a fresh clone. Needs GNU make, python3 and bash.

SHELL := bash
.SHELLFLAGS := -euo pipefail -c
.DEFAULT_GOAL := help
MAKEFLAGS += --no-builtin-rules

# uv: on PATH, else where `pip install --user` puts it, else as a module of python3. Recursive
# (=) so that it is looked up again after `uv-install` has installed it.
UV = $(or $(shell command -v uv 2>/dev/null),$(wildcard $(HOME)/.local/bin/uv),python3 -m uv)
RUN = $(UV) run --frozen
SRC_DIRS := api-schemas/src services/common/src services/nova/src services/animator/src tools/src
NODE_STAMP := node_modules/.package-lock.json

.PHONY: help bootstrap uv-install python-env node-tools system-packages run test pytest check fmt \
	schemas eval bench

help:
	@echo "make run      start NOVA and the animator on 127.0.0.1 (Ctrl-C stops both)"
	@echo "make test     the whole gate: make check, then every test (what CI runs)"
	@echo "make pytest   every test, without make check"
	@echo "make check    ruff lint, ruff format check, mypy --strict, import contracts (lint-imports)"
	@echo "make fmt      format and auto-fix"
	@echo "make schemas  regenerate api-schemas/json from the pydantic models"
	@echo "make eval     style recognizability, fidelity and stroke timing on novel texts"
	@echo "make bench    every performance figure (starts both services for the HTTP ones)"
	@echo "make bootstrap  install what the others need (each target does this itself)"

bootstrap: python-env node-tools system-packages

uv-install:
	@if ! command -v uv >/dev/null 2>&1 && ! test -x "$(HOME)/.local/bin/uv" \
	    && ! python3 -m uv --version >/dev/null 2>&1; then \
	  echo "bootstrap: installing uv with pip" >&2; \
	  python3 -m pip install --user --quiet uv 2>/dev/null \
	    || python3 -m pip install --user --break-system-packages --quiet uv 2>/dev/null \
	    || python3 -m pip install --quiet uv 2>/dev/null \
	    || pip install --quiet uv; \
	fi

python-env: uv-install
	$(UV) sync --frozen --all-packages

ifneq ($(wildcard package.json),)
node-tools: $(NODE_STAMP)
else
node-tools:
endif

# npm ci rewrites node_modules/.package-lock.json, so this runs only when the lock is newer.
$(NODE_STAMP): package.json package-lock.json
	@if command -v npm >/dev/null 2>&1; then \
	  npm ci --no-audit --no-fund && touch $@; \
	else \
	  echo "bootstrap: npm not found; tests that need the npm tools will be skipped" >&2; \
	fi

system-packages:
	@deploy/bootstrap-system.sh

run: bootstrap
	$(RUN) python -m service_common.launcher

test: check
	$(RUN) pytest

pytest: bootstrap
	$(RUN) pytest

# The import contracts (layers, independence, no cycles) are [tool.importlinter] in pyproject.toml.
check: bootstrap
	$(RUN) ruff check .
	$(RUN) ruff format --check .
	$(RUN) mypy $(SRC_DIRS)
	$(RUN) lint-imports

fmt: bootstrap
	$(RUN) ruff format .
	$(RUN) ruff check --fix .

schemas: bootstrap
	$(RUN) python -m gesture_schemas.export

eval: bootstrap
	$(RUN) python -m gesture_tools.evaluation

bench: bootstrap
	$(RUN) python -m bench
