# Thin wrapper over CMake. `make test` and `make sweep SWEEP=...` install missing packages first.
BUILD ?= build
JOBS ?= $(shell nproc)
SWEEP ?= paper_table1
PYTHON ?= /usr/bin/python3
CMAKE_FLAGS ?=
# OpenMPI is installed by default so that the MPI tests run too; DEPS_FLAGS= skips it.
DEPS_FLAGS ?= --with-mpi

.PHONY: all deps configure build test sweep figures bench clean

all: build

deps:
	@bash scripts/install_deps.sh $(DEPS_FLAGS)

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

test: build
	@ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

sweep: build
	@$(BUILD)/platoon sweep sweeps/$(SWEEP).json --results results

figures: deps
	@$(PYTHON) scripts/plot_figures.py results/$(SWEEP)

bench: build
	@$(BUILD)/platoon bench

clean:
	@rm -rf $(BUILD)
