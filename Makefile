# Thin wrapper over tools/bootstrap.sh, CMake and CTest. Every target bootstraps and builds
# as needed, so on a fresh Debian 12 machine `make test` and `make example` are enough.
BUILD   ?= build
JOBS    ?= 2
WERROR  ?= $(if $(CI),ON,OFF)
CMAKE_FLAGS ?=
PY      := /usr/bin/python3

.PHONY: all deps configure build test test-long test-all example figures bench stock format clean

all: build

deps:
	bash tools/bootstrap.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DLBFS_WERROR=$(WERROR) $(CMAKE_FLAGS)

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DLBFS_WERROR=$(WERROR) $(CMAKE_FLAGS)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

# The default suite (everything but the `long` label): what CI runs.
test: build
	cd $(BUILD) && ctest -LE long -j $(JOBS) --output-on-failure

# Slow validation runs only (they include the stock-LAMMPS check, hence `stock`), then everything.
test-long: build stock
	cd $(BUILD) && ctest -L long --output-on-failure
test-all: build stock
	cd $(BUILD) && ctest --output-on-failure

# The main job (see README.md).
example: build
	bash examples/run.sh $(BUILD)

# Every paper figure of the study from the committed results (examples/impact/results) into
# out/figures (docs/tools.md, "The study's figures"); RESULTS=dir for your own runs.
RESULTS ?= examples/impact/results
figures: deps
	$(PY) tools/study_figures.py --results $(RESULTS) -o out/figures

bench: build
	bash bench/run.sh $(BUILD)

# PLUGIN-enabled stock LAMMPS for the opt-in `stock` test (about 4 minutes).
stock: deps
	bash tools/build_stock_lammps.sh

format:
	git ls-files '*.cpp' '*.h' | xargs clang-format -i

clean:
	rm -rf $(BUILD)
