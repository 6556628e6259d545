# The two set-up commands of the README: `make demo` and `make check`.
# Everything goes through CMake; this file only names the usual jobs.
BUILD   ?= build
ASAN    ?= build-asan
JOBS    ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=
# ccache, when installed, makes rebuilds and builds in other clones cheap.
CCACHE  := $(shell command -v ccache 2>/dev/null)
LAUNCHER := $(if $(CCACHE),-DCMAKE_CXX_COMPILER_LAUNCHER=$(CCACHE))
REALDATA := $(abspath $(CURDIR)/../shared/realdata)

.PHONY: all deps configure build demo check sanitize fuzz bench golden-update clean

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(LAUNCHER) $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# The demo builds only the compiler it runs, not the tests and benchmarks.
demo: configure
	@cmake --build $(BUILD) -j $(JOBS) --target sdlc
	@echo "== sdlc examples/tube.sdl -o $(BUILD)/tube.ply --stats"
	@$(BUILD)/sdlc examples/tube.sdl -o $(BUILD)/tube.ply --stats
	@echo "== wrote $(BUILD)/tube.ply; checking it again from the file:"
	@$(BUILD)/sdlc check-mesh $(BUILD)/tube.ply | tail -n 1

check: build
	@[ -d "$(REALDATA)" ] || echo "note: $(REALDATA) is absent: the real-data tests (runtime-realdata, compiler-realdata) are skipped; under CI=true they fail"
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

sanitize: deps
	@cmake -S . -B $(ASAN) -DCMAKE_BUILD_TYPE=Debug -DSDLC_SANITIZE=ON -DSDLC_BENCH=OFF $(LAUNCHER) $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(ASAN) -j $(JOBS)
	@cd $(ASAN) && ctest --output-on-failure -j $(JOBS)

fuzz:
	@scripts/install-deps.sh --fuzz
	@scripts/fuzz.sh 60

bench: build
	@for b in $(BUILD)/bench/*_driver $(BUILD)/bench/*_bench; do [ -x "$$b" ] && { echo "== $$b"; "$$b"; }; done; true

golden-update: build
	@python3 tests/golden/run.py --sdlc $(BUILD)/sdlc --root tests/golden --update

clean:
	rm -rf $(BUILD) $(ASAN) build-fuzz
