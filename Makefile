# hypoidlab — the two commands a newcomer needs: `make study` and `make test`.
# Both create .venv from the python3.11 on PATH if it is missing and install the
# package with the pinned dependencies of requirements.lock.
PYTHON ?= python3.11
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
CORES  ?= 2
# the installer and the build backend, pinned like the dependencies (the package is built
# without build isolation, against this setuptools)
PIP_VERSION        := 26.3
SETUPTOOLS_VERSION := 80.9.0

.PHONY: study quick summary test lint clean venv

venv: $(STAMP)

$(STAMP): pyproject.toml requirements.lock Makefile
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet pip==$(PIP_VERSION) setuptools==$(SETUPTOOLS_VERSION)
	$(BIN)/python -m pip install --quiet --no-build-isolation -c requirements.lock -e ".[test]"
	touch $(STAMP)

# the report is rebuilt only when a result, a caption, a rule or the config is newer than it
REPORT := results/report.html
study: $(STAMP)
	$(BIN)/snakemake --cores $(CORES)
	@if [ ! -f $(REPORT) ] || [ -n "$$(find results workflow config Snakefile -type f -newer $(REPORT) \
	      ! -path $(REPORT) -print -quit)" ]; then \
	  echo "$(BIN)/snakemake --cores $(CORES) --report $(REPORT)"; \
	  $(BIN)/snakemake --cores $(CORES) --report $(REPORT); \
	else echo "$(REPORT) is up to date"; fi

quick: $(STAMP)
	$(BIN)/snakemake --cores $(CORES) --configfile config/quick.yaml

# the numbers the docs quote, read back from results/ (or RESULTS=...)
RESULTS ?= results
summary: $(STAMP)
	$(BIN)/python scripts/study_summary.py $(RESULTS)

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks scripts

test: $(STAMP) lint
	$(BIN)/python -m pytest

clean:
	rm -rf results results-quick .snakemake
