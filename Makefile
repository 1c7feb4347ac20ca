# Quick start: `make demo` runs the main job on the bundled case library, `make test` runs the tests.
# Both create .venv on first use (a fresh machine needs only Python 3.11 and pip).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin

# Both install with constraints.txt: the versions the published tables were made with (OpenCV's
# SIFT changes between releases), so `make demo` prints the README's table.
# The main job needs only the core; the tests need the dev extras (browser, cluster, simulator).
$(VENV)/.core: pyproject.toml constraints.txt
	test -d $(VENV) || $(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -c constraints.txt -e .
	touch $@

$(VENV)/.dev: $(VENV)/.core
	$(BIN)/pip install --quiet -c constraints.txt -e '.[dev]'
	touch $@

.PHONY: demo test bench
demo: $(VENV)/.core
	@echo "make demo 1/2: encoding the 324 bundled demonstrations on 2 processes (the first time only)" >&2
	$(BIN)/vcbr encode cases/tabletop --workers 2
	@echo "make demo 2/2: the evaluation under the paper's protocols" >&2
	$(BIN)/vcbr evaluate cases/tabletop

test: $(VENV)/.dev
	$(BIN)/python -m pytest -n 2 --dist loadfile

bench: $(VENV)/.dev
	$(BIN)/vcbr bench
