# The two commands of the quick start, and a few more for developers.
#   make run    install what is missing, build, run the default pipeline
#   make test   install what is missing, build, run every test
PRESET ?= dev
BUILD_DIR ?= build
PIPELINE ?= pipelines/grasp.yaml
FUZZ_SECONDS ?= 60

.PHONY: all deps build run test asan tsan fuzz bench install clean

all: build

deps:
	@bash scripts/install-deps.sh

build: deps
	cmake --preset $(PRESET)
	cmake --build --preset $(PRESET)

run: build
	$(BUILD_DIR)/bin/pipe-run $(PIPELINE) --stats

test: build
	ctest --preset $(PRESET)

asan:
	@bash scripts/install-deps.sh
	cmake --preset asan
	cmake --build --preset asan
	ctest --preset asan

tsan:
	@bash scripts/install-deps.sh
	cmake --preset tsan
	cmake --build --preset tsan
	ctest --preset tsan

fuzz:
	@bash scripts/install-deps.sh --fuzz
	bash scripts/fuzz.sh $(FUZZ_SECONDS)

bench:
	@bash scripts/install-deps.sh --bench
	bash bench/run_benchmarks.sh

install: build
	cmake --install $(BUILD_DIR) --prefix $(or $(PREFIX),/usr/local)

clean:
	rm -rf build build-release build-asan build-tsan build-fuzz
