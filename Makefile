# Thin wrapper over CMake presets. Every target installs missing dependencies first.
JOBS ?= 2
MISSION ?= config/missions/default.yaml
FUZZ_SECONDS ?= 60
ARGS ?=
BIN := build/release/apps/aerobat

.PHONY: all deps build run test bench asan tsan fuzz debug format clean

all: build

deps:
	@bash scripts/install-deps.sh

build/release/CMakeCache.txt: | deps
	cmake --preset release

build: deps build/release/CMakeCache.txt
	cmake --build --preset release -j $(JOBS)

run: build
	$(BIN) run $(MISSION) $(ARGS)

test: build
	ctest --preset release -j $(JOBS) --timeout 600

bench: build
	bash tests/bench/run_benchmarks.sh build/release

asan: deps
	cmake --preset asan
	cmake --build --preset asan -j $(JOBS)
	ctest --preset asan -j $(JOBS) --timeout 1200

tsan: deps
	cmake --preset tsan
	cmake --build --preset tsan -j $(JOBS)
	ctest --preset tsan -j $(JOBS) --timeout 1200

# libFuzzer targets (clang, ASan+UBSan; tests/fuzz/): build, then run each for FUZZ_SECONDS.
fuzz: deps
	cmake --preset fuzz
	cmake --build --preset fuzz -j $(JOBS)
	bash tests/fuzz/run_fuzzers.sh build/fuzz $(FUZZ_SECONDS)

debug: deps
	cmake --preset debug
	cmake --build --preset debug -j $(JOBS)

format:
	find core middleware sim estimation mapping planning control apps tests \
	  \( -name '*.hpp' -o -name '*.cpp' \) -print0 | xargs -0 clang-format -i

clean:
	rm -rf build
