# make demo: set up .venv with what rendering needs and render the sample.
# make test: also install the test tools and run the suite.
# make check: lint, schema and sample staleness, then the suite (CI runs `make check test`:
# make builds each target once, so the suite runs once). make types: mypy (clean when
# committed; joins check once the work in progress on constraints/ is typed too).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
RUN_STAMP := $(VENV)/.installed-run
DEV_STAMP := $(VENV)/.installed-dev
# extra arguments for `make bench`, e.g. make bench ARGS=--quick
ARGS ?=

.PHONY: demo test lint format types schemas schemas-check samples samples-check docs-images check bench bench-quick bench-synfig fuzz clean

# the tool and what rendering needs: `pip install -e .`
$(RUN_STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e .
	touch $(RUN_STAMP)

# the test, lint and type-checking tools on top, and the video and mesh extras so that the MP4,
# glTF and STL tests run (and mypy sees trimesh), and the PNG tests run on both rasterisers, and the Dask tests:
# `pip install -e '.[dev,video,mesh,fast,dask]'`
$(DEV_STAMP): $(RUN_STAMP) pyproject.toml
	$(BIN)/python -m pip install --quiet -e '.[dev,video,mesh,fast,dask]'
	touch $(DEV_STAMP)

demo: $(RUN_STAMP)
	$(BIN)/inbetween samples/mickey.yaml -o frames; status=$$?; \
	  [ $$status -le 1 ] || exit $$status
	@echo "frames written to $(CURDIR)/frames (frame_NNNN.svg, frame_NNNN.png, report.md, report.json)"
	@echo "run the tool yourself as $(BIN)/inbetween (or after: . $(BIN)/activate)"

# two processes, a test file each at a time (module fixtures are made once): about half
# the time on two cores; `$(BIN)/python -m pytest` runs it in one process
test: $(DEV_STAMP)
	$(BIN)/python -m pytest -n 2 --dist loadfile

lint: $(DEV_STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

format: $(DEV_STAMP)
	$(BIN)/ruff format .
	$(BIN)/ruff check --fix .

# mypy over the files named in pyproject.toml [tool.mypy] (inbetween_cli and tools)
types: $(DEV_STAMP)
	$(BIN)/mypy

schemas: $(RUN_STAMP)
	$(BIN)/inbetween schema > schemas/scene.schema.json
	$(BIN)/inbetween schema --report > schemas/report.schema.json

# fails when a checked-in schema is not what the code makes: run `make schemas`
schemas-check: $(RUN_STAMP)
	$(BIN)/inbetween schema | diff -u schemas/scene.schema.json -
	$(BIN)/inbetween schema --report | diff -u schemas/report.schema.json -

# every sample from its generator in tools/samples/ (the constraint samples snapped)
samples: $(RUN_STAMP)
	$(BIN)/python -m tools.samples

# fails when a committed sample is not what its generator makes: run `make samples`
samples-check: $(RUN_STAMP)
	$(BIN)/python -m tools.samples --check

# the README's pictures (thesis Fig. 1.2 and 1.3) and docs/constraints.md's repair before and
# after, drawn by the tool itself; the suite fails when they are stale
# (tests/review/test_docs_images.py reads the commands from here)
docs-images: $(RUN_STAMP)
	$(BIN)/inbetween sheet samples/mickey.yaml -o docs/images/mickey-sheet.png --overlay --every 12 --cols 5 --cell-width 200 --force -q
	$(BIN)/inbetween sheet samples/mickey-b1.yaml -o docs/images/mickey-b1-sheet.png --overlay --every 12 --cols 5 --cell-width 200 --force -q
	$(BIN)/inbetween sheet samples/mickey.yaml -o docs/images/mickey-repair-before.png --overlay --frames 24:48 --every 6 --cols 5 --cell-width 200 --force -q
	$(BIN)/inbetween sheet samples/mickey.yaml -o docs/images/mickey-repair-after.png --overlay --frames 24:48 --every 6 --cols 5 --cell-width 200 --force -q --repair

# the cheap checks first, the suite last (it also fails on stale samples and schemas)
check: lint types schemas-check samples-check test

bench: $(DEV_STAMP)
	$(BIN)/python -m bench $(ARGS)

bench-quick: $(DEV_STAMP)
	$(BIN)/python -m bench --quick

# the stress scene as a Synfig .sif, timed in both tools; skips where synfig is absent
bench-synfig: $(DEV_STAMP)
	$(BIN)/python -m bench.synfig

fuzz: $(DEV_STAMP)
	INBETWEEN_FUZZ_EXAMPLES=2000 $(BIN)/python -m pytest tests/robustness/test_fuzz.py

clean:
	rm -rf $(VENV) frames .pytest_cache .hypothesis .mypy_cache
