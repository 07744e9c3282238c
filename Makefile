# circlecut: `make demo` and `make test` set everything up from the package registries.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
export VIRTUAL_ENV := $(abspath $(VENV))

.PHONY: demo test test-rust test-python test-web web install vectors findings bench serve clean

$(BIN)/maturin:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet "maturin>=1.5,<2" "numpy>=1.24" "pytest>=7" "hypothesis>=6.80" \
		"matplotlib>=3.7" "shapely>=2" "geopandas>=0.14" "svgelements>=1.9" "ezdxf>=1.1"

install: $(BIN)/maturin
	$(BIN)/maturin develop --release --quiet

demo: install web
	$(BIN)/circlecut demo out
	$(BIN)/circlecut gallery out/gallery --editor ../../web/dist/index.html
	$(BIN)/circlecut findings out/findings.md
	@echo "the curve editor: web/dist/index.html (or make serve)"

test: test-rust test-python test-web

test-rust:
	cargo test -p circlecut

test-python: install
	$(BIN)/python -m pytest

# The TypeScript port and the editor: npm packages from the lock file, Debian's chromium for the
# browser suite (installed with apt when missing; no browser download).
web/node_modules/.package-lock.json: web/package.json web/package-lock.json
	cd web && npm ci --no-audit --no-fund --loglevel=error

web: web/node_modules/.package-lock.json
	cd web && npx vite build --logLevel warn

/usr/bin/chromium:
	if [ "$$(id -u)" = 0 ]; then apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium; \
	else sudo apt-get update -qq && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium; fi

test-web: web install /usr/bin/chromium
	cd web && npx tsc --noEmit && npx tsc -p tsconfig.lib.json && npx vitest run
	cd web && CIRCLECUT_PYTHON=$(abspath $(BIN))/python npx vitest run --config vitest.e2e.config.ts

# Builds the editor and serves it on localhost.
serve: web
	@echo "circlecut editor at http://127.0.0.1:5178/ (Ctrl+C stops)"
	cd web && npx vite preview --port 5178 --strictPort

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
	rm -rf $(VENV) target out web/node_modules web/dist
