# Particle-filter source-localization bench: the one entry point.
#   make sim    the paper's experiment closed-loop on the RTL (issue 4; not yet built)
#   make test   the whole test suite
#   make venv   only bootstrap .venv/ from host/requirements.lock
SHELL := /bin/bash
.DEFAULT_GOAL := help

PYTHON_BOOT ?= $(shell command -v python3.11 2>/dev/null)
VENV        := .venv
PY          := $(VENV)/bin/python
STAMP       := $(VENV)/.installed
LOCK        := host/requirements.lock
PYTEST_ARGS ?=

.PHONY: help venv tools test lock clean bench-model

help:
	@echo "make venv         create .venv/ from pinned versions (done by every target on first use)"
	@echo "make test         run the whole test suite (what CI runs)"
	@echo "make bench-model  time the golden model beside a plain numpy SIR (docs/perf.md)"
	@echo "make tools        check (and as root on Debian, install) iverilog"
	@echo "make clean        remove build outputs (keeps .venv/)"

venv: $(STAMP)

$(STAMP): $(LOCK) host/pyproject.toml
	@if [ -z "$(PYTHON_BOOT)" ]; then \
	  echo "error: Python 3.11 is needed to build .venv/ (python3.11 not on PATH)."; \
	  echo "       On Debian/Ubuntu: apt-get install python3.11 python3.11-venv"; exit 1; fi
	@echo "bootstrapping $(VENV)/ with $(PYTHON_BOOT) from $(LOCK) ..."
	@rm -rf $(VENV)
	@$(PYTHON_BOOT) -m venv $(VENV)
	@$(PY) -m pip install -q --disable-pip-version-check -r $(LOCK)
	@$(PY) -m pip install -q --disable-pip-version-check --no-deps --no-build-isolation -e host
	@touch $@
	@echo "$(VENV)/ ready"

# System tools the RTL flow needs.  As root on Debian/Ubuntu they are installed;
# otherwise the exact command is printed and make stops.
tools:
	@if ! command -v iverilog >/dev/null 2>&1; then \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	    echo "installing iverilog with apt-get ..."; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq iverilog; \
	  else \
	    echo "error: iverilog (Icarus Verilog 11) is missing. Install it with:"; \
	    echo "       sudo apt-get install -y iverilog"; exit 1; \
	  fi; \
	fi

test: $(STAMP) tools
	$(VENV)/bin/pytest -q tests $(PYTEST_ARGS)

bench-model: $(STAMP)
	$(VENV)/bin/pfhost bench model

# Re-pin: build a scratch venv from requirements.txt and freeze it into the lock file.
lock:
	@rm -rf build/lockvenv && $(PYTHON_BOOT) -m venv build/lockvenv
	@build/lockvenv/bin/pip install -q -r host/requirements.txt setuptools==80.9.0
	@{ echo "# Every package of .venv/, pinned. Regenerate with 'make lock' after changing requirements.txt."; \
	   build/lockvenv/bin/pip freeze --all | grep -v '^pip=='; } > $(LOCK)
	@echo "wrote $(LOCK)"

clean:
	rm -rf build sim_build .pytest_cache
