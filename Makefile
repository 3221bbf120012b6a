# Thin wrapper over CMake. `make test`, `make sweep SWEEP=...` and `make platoon` install missing
# packages first (scripts/install_deps.sh, apt-get).
#   make platoon      the binary only (and the libraries it links): what a sweep needs
#   make sweep        make platoon, then run sweeps/$(SWEEP).json into results/
#   make build        everything, the test suites included
#   make test         make build, then every test (installing headless Chromium for the page test)
#   make figures      draw results/$(SWEEP)'s figures again and write its page (scripts/draw_sweep.py)
#   make python       the Python package (build/python/platoon: PYTHONPATH=build/python imports it)
#   make install      the binary, its scripts and the Python package under PREFIX (~/.local):
#                     bin/, share/platoon/, and the package where /usr/bin/python3 reads it
#                     (~/.local/lib/python3.X/site-packages: the user's site)
BUILD ?= build
JOBS ?= $(shell nproc)
SWEEP ?= paper_table1
PYTHON ?= /usr/bin/python3
CMAKE_FLAGS ?=
# OpenMPI is installed by default so that the MPI tests run too; DEPS_FLAGS= skips it.
DEPS_FLAGS ?= --with-mpi
# `make test` also installs headless Chromium for the page test (about 50 s once); TEST_DEPS_FLAGS=
# skips it (the test then skips, loudly, outside CI).
TEST_DEPS_FLAGS ?= --with-pages

PREFIX ?= $(HOME)/.local

.PHONY: all deps configure platoon python build test sweep figures bench install clean

all: build

deps:
	@bash scripts/install_deps.sh $(DEPS_FLAGS)

# One build folder for every target: `make platoon` builds only the binary's targets in it, and
# a later `make test` adds the test suites without rebuilding what is there.
configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null

platoon: configure
	@cmake --build $(BUILD) -j$(JOBS) --target platoon

python: configure
	@cmake --build $(BUILD) -j$(JOBS) --target platoon_python

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

test: build
	@bash scripts/install_deps.sh $(TEST_DEPS_FLAGS)
	@ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

sweep: platoon
	@$(BUILD)/platoon sweep sweeps/$(SWEEP).json --results results

figures: deps
	@$(PYTHON) scripts/draw_sweep.py results/$(SWEEP)

install: platoon python
	@cmake --install $(BUILD) --prefix $(PREFIX)

bench: platoon
	@$(BUILD)/platoon bench

clean:
	@rm -rf $(BUILD)
