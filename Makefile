# The two commands a user needs: `make demo` and `make test`. Both set up the machine if needed.
BUILD ?= build
JOBS ?= $(shell nproc)
# Extra CMake options, e.g. CMAKE_FLAGS=-DFEASIFLOW_NATIVE=OFF for a portable build.
CMAKE_FLAGS ?=
# Fuzzing time per harness (make fuzz): short by default, FUZZ_SECONDS=600 for a real run.
FUZZ_SECONDS ?= 30

.PHONY: setup build demo test bench sanitize fuzz clean

setup:
	@bash scripts/setup

build: setup
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	@bash scripts/demo $(BUILD)/bin/feasiflow

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	@$(BUILD)/bin/bench_geometry
	@$(BUILD)/bin/bench_dataset

# The test suite built with AddressSanitizer and UndefinedBehaviorSanitizer, in its own build folder.
# Not the install test: its example is built unsanitised against the sanitised libraries.
sanitize: export UBSAN_OPTIONS ?= print_stacktrace=1
sanitize: export LSAN_OPTIONS ?= suppressions=$(CURDIR)/tests/sanitize/lsan_suppressions.txt
sanitize: setup
	@cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=Release -DFEASIFLOW_SANITIZE=ON -DFEASIFLOW_BENCH=OFF $(CMAKE_FLAGS) >/dev/null
	@cmake --build build-sanitize -j $(JOBS)
	@cd build-sanitize && ctest --output-on-failure -j $(JOBS) -E '^Packaging\.'

# The libFuzzer harnesses of tests/fuzz (clang), each fuzzed for FUZZ_SECONDS (scripts/fuzz).
fuzz: setup
	@FUZZ_SECONDS=$(FUZZ_SECONDS) FUZZ_JOBS=$(JOBS) bash scripts/fuzz

clean:
	rm -rf $(BUILD) build-sanitize build-fuzz
