# The two set-up commands of the README: `make demo` and `make check`.
# Everything goes through CMake; this file only names the usual jobs.
BUILD   ?= build
ASAN    ?= build-asan
JOBS    ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=

.PHONY: all deps build demo check sanitize fuzz bench golden-update clean

all: build

deps:
	@scripts/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	@echo "== sdlc examples/tube.sdl -o $(BUILD)/tube.ply --stats"
	@$(BUILD)/sdlc examples/tube.sdl -o $(BUILD)/tube.ply --stats
	@echo "== wrote $(BUILD)/tube.ply; checking it again from the file:"
	@$(BUILD)/sdlc check-mesh $(BUILD)/tube.ply | tail -n 1

check: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

sanitize: deps
	@cmake -S . -B $(ASAN) -DCMAKE_BUILD_TYPE=Debug -DSDLC_SANITIZE=ON -DSDLC_BENCH=OFF $(CMAKE_FLAGS) >/dev/null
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
