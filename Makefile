# circlecut: `make demo` and `make test` set everything up from the package registries.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
export VIRTUAL_ENV := $(abspath $(VENV))

# What the demo needs: the build tool, the runtime package (numpy) and the plot extra.
DEMO_TOOLS := "maturin>=1.5,<2" "numpy>=1.24" "matplotlib>=3.7"
# What the tests and the linters need beside it, pinned where their output is checked (formatting, types).
DEV_TOOLS := "pytest>=7" "pytest-xdist>=3" "hypothesis>=6.80" "shapely>=2" "geopandas>=0.14" "svgelements>=1.9" "ezdxf>=1.1" \
	"pygcode>=0.2" "fonttools>=4.50" "pyarrow>=14" "pyogrio>=0.7" "dask[dataframe,distributed]>=2024.1" "dask-geopandas>=0.4" "orjson>=3.9" \
	"ruff==0.17.7" "mypy==2.4.1" "build>=1.2" "twine>=5" "sphinx==9.0.4" "numpydoc==1.11.0"
# What the extension is built from: it is rebuilt only when one of these changes.
NATIVE_SOURCES := $(shell find crates -name '*.rs' -o -name Cargo.toml) Cargo.toml Cargo.lock pyproject.toml
PY_DIRS := python tests tools bench hosts

.PHONY: demo test check test-rust test-python test-web web install vectors findings fuzz bench serve clean \
	lint lint-rust lint-python lint-web fmt package docs postgres qgis-plugin

$(BIN)/maturin:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet $(DEMO_TOOLS)

$(VENV)/.dev-tools: $(BIN)/maturin
	$(BIN)/python -m pip install --quiet $(DEV_TOOLS)
	@touch $@

# The extension, built in place (its log is shown only when the build fails).
$(VENV)/.native: $(BIN)/maturin $(NATIVE_SOURCES)
	@$(BIN)/maturin develop --release --quiet > $(VENV)/native.log 2>&1 || { cat $(VENV)/native.log; exit 1; }
	@touch $@

# The extension and every development tool (the demo needs only the first).
install: $(VENV)/.native $(VENV)/.dev-tools

demo: $(VENV)/.native web
	$(BIN)/circlecut demo out --editor ../web/dist/index.html
	@echo "the curve editor: web/dist/index.html (or make serve)"

test: test-rust test-python test-web

test-rust:
	cargo test -p circlecut --quiet

# PostGIS reads the WKT curves back in the tests (Debian's packages, installed with apt when missing).
POSTGIS := /usr/share/postgresql/15/extension/postgis.control
$(POSTGIS):
	@start=$$(date +%s); \
	if [ "$$(id -u)" = 0 ]; then apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq postgresql-15-postgis-3; \
	else sudo apt-get update -qq && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq postgresql-15-postgis-3; fi && \
	echo "apt: postgresql-15-postgis-3 installed in $$(( $$(date +%s) - start )) s (a host program, apart from the test time)"

# The PostgreSQL extension (crates/circlecut-pg, `CREATE EXTENSION circlecut`): cargo-pgrx and the
# build under target/, against Debian's PostgreSQL 15 (its headers and libclang from apt), installed
# into that server's folders. The extension builds only when its sources or the core's change.
PG_CONFIG := /usr/bin/pg_config
PG_HEADERS := /usr/include/postgresql/15/server/postgres.h
PGRX := target/tools/bin/cargo-pgrx
PGRX_ENV := PGRX_HOME=$(abspath target/pgrx) CARGO_TARGET_DIR=$(abspath target/pg)
PG_SOURCES := $(shell find crates/circlecut/src crates/circlecut-pg/src -name '*.rs') crates/circlecut/Cargo.toml \
	crates/circlecut-pg/Cargo.toml crates/circlecut-pg/Cargo.lock crates/circlecut-pg/circlecut.control
PG_EXTENSION := /usr/share/postgresql/15/extension/circlecut.control
SUDO := $(if $(filter 0,$(shell id -u)),,sudo)

$(PG_HEADERS):
	@start=$$(date +%s); \
	$(SUDO) apt-get update -qq && $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq postgresql-server-dev-15 libclang-dev && \
	echo "apt: postgresql-server-dev-15 and libclang-dev installed in $$(( $$(date +%s) - start )) s (a host program's headers, apart from the test time)"

# A debug build without debug info: cargo-pgrx only drives the build, and compiles in half the time
# unoptimised (96 s here, against 120 s with debug info).
$(PGRX):
	CARGO_PROFILE_DEV_DEBUG=0 cargo install --debug --locked --quiet cargo-pgrx@0.18.1 --root target/tools

target/pg/.installed: $(PGRX) $(PG_HEADERS) $(POSTGIS) $(PG_SOURCES)
	@mkdir -p target/pgrx target/pg
	@test -f target/pgrx/config.toml || $(PGRX_ENV) $(PGRX) pgrx init --pg15 $(PG_CONFIG) > /dev/null
	cd crates/circlecut-pg && $(PGRX_ENV) ../../$(PGRX) pgrx package --pg-config $(PG_CONFIG) > $(abspath target/pg/package.log) 2>&1 \
		|| { cat $(abspath target/pg/package.log); exit 1; }
	$(SUDO) cp -r target/pg/release/circlecut-pg15/usr/. /usr/
	@touch $@
	@echo "postgres: the circlecut extension is installed (CREATE EXTENSION circlecut; after postgis)"

postgres: target/pg/.installed

# Inkscape, whose Python and inkex run the extension in hosts/inkscape (Debian's package).
/usr/bin/inkscape:
	@start=$$(date +%s); \
	$(SUDO) apt-get update -qq && $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq inkscape && \
	echo "apt: inkscape installed in $$(( $$(date +%s) - start )) s (a host program, apart from the test time)"

# QGIS, whose qgis_process runs the plugin's algorithms headless (Debian's packages).
/usr/bin/qgis_process:
	@start=$$(date +%s); \
	$(SUDO) apt-get update -qq && $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq qgis python3-qgis && \
	echo "apt: qgis installed in $$(( $$(date +%s) - start )) s (a host program, apart from the test time)"

# The QGIS plugin as a zip that carries the circlecut package (Plugins → Install from ZIP).
qgis-plugin: $(VENV)/.native
	$(BIN)/python tools/qgis_plugin.py out/circlecut-qgis.zip

# Both cores: the tests are spread over one worker process per core.
test-python: install $(POSTGIS) postgres /usr/bin/inkscape /usr/bin/qgis_process
	$(BIN)/python -m pytest -n auto

# The developer's loop: every suite, one case of each slow test, fewer hypothesis examples.
check: install web /usr/bin/chromium
	cargo test -p circlecut --quiet
	CIRCLECUT_CHECK=1 $(BIN)/python -m pytest -n auto
	cd web && npx tsc --noEmit && rm -rf lib && npx tsc -p tsconfig.lib.json && npx vitest run
	cd web && CIRCLECUT_PYTHON=$(abspath $(BIN))/python npx vitest run --config vitest.e2e.config.ts

# The TypeScript port and the editor: npm packages from the lock file, Debian's chromium for the
# browser suite (installed with apt when missing; no browser download).
web/node_modules/.package-lock.json: web/package.json web/package-lock.json
	cd web && npm ci --no-audit --no-fund --loglevel=error

web: web/node_modules/.package-lock.json
	cd web && npx vite build --logLevel warn

/usr/bin/chromium:
	@start=$$(date +%s); \
	if [ "$$(id -u)" = 0 ]; then apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium; \
	else sudo apt-get update -qq && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium; fi && \
	echo "apt: chromium installed in $$(( $$(date +%s) - start )) s (a host program, apart from the test time)"

test-web: web install /usr/bin/chromium
	cd web && npx tsc --noEmit && rm -rf lib && npx tsc -p tsconfig.lib.json && npx vitest run
	cd web && CIRCLECUT_PYTHON=$(abspath $(BIN))/python npx vitest run --config vitest.e2e.config.ts

# Every habit CI holds the code to: formatting, lints, types, docs, and generated files that are current.
lint: lint-rust lint-python lint-web docs

# The Python API reference (Sphinx and numpydoc, from the docstrings) into out/docs/index.html; any
# warning fails it, and so does a public function without its Parameters, Returns or Examples.
docs: install
	rm -rf out/docs
	$(BIN)/python -m sphinx -W --keep-going -q -b html docs/reference out/docs
	@echo "the API reference: out/docs/index.html"

lint-rust:
	cargo fmt --all --check
	cargo fmt --manifest-path crates/circlecut-pg/Cargo.toml --check
	cargo clippy --workspace --all-targets --quiet -- -D warnings
	RUSTDOCFLAGS="-D warnings" cargo doc --no-deps -p circlecut --quiet

lint-python: install
	$(BIN)/ruff check $(PY_DIRS)
	$(BIN)/ruff format --check $(PY_DIRS)
	$(BIN)/mypy
	$(BIN)/python tools/make_vectors.py --check

lint-web: web/node_modules/.package-lock.json
	cd web && npx biome ci . && npx tsc --noEmit

# Rewrites what the linters would have: Rust, Python and TypeScript formatting and safe fixes.
fmt: $(VENV)/.dev-tools web/node_modules/.package-lock.json
	cargo fmt --all
	cargo fmt --manifest-path crates/circlecut-pg/Cargo.toml
	$(BIN)/ruff check --fix --quiet $(PY_DIRS)
	$(BIN)/ruff format --quiet $(PY_DIRS)
	cd web && npx biome check --write .

# The three packages as they would be published, checked without publishing: the crate
# (cargo publish --dry-run), the Python sdist and wheel (twine check), the npm tarball (with its types).
package: install web
	cargo publish --dry-run -p circlecut --quiet --allow-dirty
	rm -rf out/dist && mkdir -p out && $(BIN)/python -m build --outdir out/dist > out/build.log 2>&1 || { cat out/build.log; exit 1; }
	$(BIN)/twine check --strict out/dist/*
	mkdir -p out && cd web && npm pack --dry-run --json --loglevel=error > ../out/npm-pack.json  # its prepack builds lib/
	$(BIN)/python tools/check_packages.py out

# Regenerates tests/vectors/, web/src/registry.ts, web/src/rules/index.ts, presets and the npm
# version from the core (review the diff before committing it).
vectors: install
	$(BIN)/python tools/make_vectors.py tests/vectors

# Builds the editor and serves it on localhost.
serve: web
	@echo "circlecut editor at http://127.0.0.1:5178/ (Ctrl+C stops)"
	cd web && npx vite preview --port 5178 --strictPort

# Times circlecut beside the speed of light, numpy, shapelysmooth, turf and PostGIS (installed from
# Debian's packages when missing, in a throwaway cluster); writes bench/results.md.
# The fuzz suites for longer than `make test` runs them (about 3 minutes here): every public Rust
# entry point (crates/circlecut/tests/fuzz.rs) and the Python API and readers (tests/test_fuzz.py).
fuzz: install
	CIRCLECUT_FUZZ_CASES=300000 cargo test -p circlecut --release --quiet --test fuzz
	CIRCLECUT_FUZZ_EXAMPLES=3000 $(BIN)/python -m pytest -q tests/test_fuzz.py \
		tests/test_reliability.py::test_every_scheme_gives_finite_points_or_a_typed_error

bench: install
	$(BIN)/python -m pip install --quiet shapely shapelysmooth
	cd bench && npm install --no-audit --no-fund --silent
	$(BIN)/python bench/run.py
	cargo bench -p circlecut --bench subdivide

# Rewrites docs/findings.md from measurements.
findings: install
	$(BIN)/circlecut findings docs/findings.md

clean:
	rm -rf $(VENV) target out web/node_modules web/dist web/lib
