# Quick start: `make demo` runs the main job on the bundled case library, `make test` runs the tests.
# Both create .venv on first use (a fresh machine needs only Python 3.11 and pip).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin

$(BIN)/vcbr: pyproject.toml
	test -d $(VENV) || $(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[dev]'
	touch $(BIN)/vcbr

.PHONY: demo test bench
demo: $(BIN)/vcbr
	$(BIN)/vcbr evaluate cases/tabletop

test: $(BIN)/vcbr
	$(BIN)/python -m pytest -n 2 --dist loadfile

bench: $(BIN)/vcbr
	$(BIN)/vcbr bench
