# make demo: set up .venv and render the sample; make test: set up and run the suite.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test lint format schemas check bench bench-synfig fuzz clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/inbetween samples/mickey.yaml -o frames; status=$$?; \
	  [ $$status -le 1 ] || exit $$status
	@echo "frames written to $(CURDIR)/frames (frame_NNNN.svg, frame_NNNN.png, report.md, report.json)"

test: $(STAMP)
	$(BIN)/python -m pytest

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

format: $(STAMP)
	$(BIN)/ruff format .
	$(BIN)/ruff check --fix .

schemas: $(STAMP)
	$(BIN)/inbetween schema > schemas/scene.schema.json
	$(BIN)/inbetween schema --report > schemas/report.schema.json

check: lint test
	$(BIN)/inbetween schema | diff -u schemas/scene.schema.json -

bench: $(STAMP)
	$(BIN)/python -m bench

# the stress scene as a Synfig .sif, timed in both tools; skips where synfig is absent
bench-synfig: $(STAMP)
	$(BIN)/python -m bench.synfig

fuzz: $(STAMP)
	INBETWEEN_FUZZ_EXAMPLES=2000 $(BIN)/python -m pytest tests/robustness/test_fuzz.py

clean:
	rm -rf $(VENV) frames .pytest_cache .hypothesis
