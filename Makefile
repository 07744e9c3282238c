# circlecut: `make demo` and `make test` set everything up from the package registries.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
export VIRTUAL_ENV := $(abspath $(VENV))

.PHONY: demo test test-rust test-python install vectors findings bench clean

$(BIN)/maturin:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet "maturin>=1.5,<2" "numpy>=1.24" "pytest>=7" "hypothesis>=6.80" \
		"matplotlib>=3.7" "shapely>=2" "geopandas>=0.14" "svgelements>=1.9" "ezdxf>=1.1"

install: $(BIN)/maturin
	$(BIN)/maturin develop --release --quiet

demo: install
	$(BIN)/circlecut demo out
	$(BIN)/circlecut gallery out/gallery
	$(BIN)/circlecut findings out/findings.md

test: test-rust test-python

test-rust:
	cargo test -p circlecut

test-python: install
	$(BIN)/python -m pytest

# Regenerates tests/vectors/ from the core (review the diff before committing it).
vectors: install
	$(BIN)/python tools/make_vectors.py tests/vectors

# Times circlecut beside the speed of light, numpy, shapelysmooth, turf and PostGIS (installed from
# Debian's packages when missing, in a throwaway cluster); writes bench/results.md.
bench: install
	$(BIN)/python -m pip install --quiet shapely shapelysmooth
	cd bench && npm install --no-audit --no-fund --silent
	$(BIN)/python bench/run.py
	cargo bench -p circlecut --bench subdivide

# Rewrites docs/findings.md from measurements.
findings: install
	$(BIN)/circlecut findings docs/findings.md

clean:
	rm -rf $(VENV) target out
