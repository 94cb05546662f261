# All set-up is here: the first target run creates .venv from pyproject.toml.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
export PYTHONHASHSEED := 0
export PIP_DISABLE_PIP_VERSION_CHECK := 1

.PHONY: regenerate emit compare check test quick lint format validate atlas bench stability figures docs clean-venv

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[derive,dev,plot,fast,progress,distributed,docs]"
	touch $(STAMP)

## regenerate: re-derive, write generated/ and reports/comparison.{md,json}; the Monte Carlo
## evidence is cached by the content it checks (FULL=1 recomputes everything)
regenerate: $(STAMP)
	$(BIN)/python -m derivation emit
	$(BIN)/python -m verification comparison $(if $(FULL),--full,)

emit: $(STAMP)
	$(BIN)/python -m derivation emit

## compare: only the derived-vs-paper report
compare: $(STAMP)
	$(BIN)/python -m verification comparison $(if $(FULL),--full,)

## check: fail if the committed generated/ is stale
check: $(STAMP)
	$(BIN)/python -m derivation check

## test: the test suite (long validations excluded); freshness of generated/ is one of its tests
test: $(STAMP)
	OPENBLAS_NUM_THREADS=1 $(BIN)/python -m pytest -m "not validate" -q

## quick: the test suite without the statistical runs (marker 'slow'); the derivation and the cost
## calibration persist in .cache/tests between runs
quick: $(STAMP)
	OPENBLAS_NUM_THREADS=1 ROUGHGAS_TEST_CACHE=$(CURDIR)/.cache/tests $(BIN)/python -m pytest -m "not slow and not validate" -q

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

format: $(STAMP)
	$(BIN)/ruff format .
	$(BIN)/ruff check --fix .

## validate: DSMC validation and theory against DSMC (reports/), then the long tests (marker 'validate')
validate: $(STAMP)
	$(BIN)/python -m verification dsmc-validation verification sonine
	$(BIN)/python -m pytest -m validate -q; rc=$$?; [ $$rc -eq 0 ] || [ $$rc -eq 5 ]

## atlas: the HCS atlas, DSMC steady states over the parameter box (reports/atlas.*, the maps and
## roughgas/data/atlas.json); resumable from .cache/atlas; ATLAS_ARGS="--workers 2" or "--dask ADDRESS"
ATLAS_ARGS ?= --workers 2
atlas: $(STAMP)
	$(BIN)/python -m verification atlas $(ATLAS_ARGS)

## stability: every public numeric function against mpmath, reports/stability.md
stability: $(STAMP)
	$(BIN)/python -m verification stability

## figures: every scene in scenes/ as written (its own statistics) into figures/, and the total time;
## finished simulation steps are kept in figures/*/steps/, so a rerun costs seconds.
## FORMATS=png,svg,pdf adds vector output (needs the run CLI's --format)
figures: $(STAMP)
	@start=$$(date +%s); \
	for s in scenes/fig*.toml; do \
	  $(BIN)/python -m roughgas run $$s --out figures/$$(basename $$s .toml) $(if $(FORMATS),--format $(FORMATS),) || exit 1; \
	done; \
	echo "make figures: $$(( $$(date +%s) - start )) s for $$(ls scenes/fig*.toml | wc -l) scenes"

## docs: the documentation site (Sphinx, MyST, numpydoc, pydata theme) into docs/_build/html;
## warnings are errors, as in tests/test_docs.py
docs: $(STAMP)
	$(BIN)/python -m sphinx -W --keep-going -n -b html docs docs/_build/html

## bench: speed ratios (reports/bench.md) and what accuracy costs (reports/accuracy.md)
bench: $(STAMP)
	$(BIN)/python -m benchmarks
	$(BIN)/python -m verification accuracy --full

clean-venv:
	rm -rf $(VENV)
