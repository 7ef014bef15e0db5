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
# intercept_tls_get_addr=0: LeakSanitizer misreads glibc's dynamic TLS blocks of some libraries and
# its tracer crashes at exit ("Tracer caught signal 11"); without it no dynamic TLS is scanned.
sanitize: export LSAN_OPTIONS ?= suppressions=$(CURDIR)/tests/sanitize/lsan_suppressions.txt:intercept_tls_get_addr=0
# Processes mpirun starts check no leaks (ASan and UBSan still run in them): Open MPI's allocations
# there have two-frame stacks no suppression can name, and unwinding them in full
# (fast_unwind_on_malloc=0) deadlocks the two-rank report. Every command the ranks run is also run,
# leak-checked, as one process by the same tests.
sanitize: export FEASIFLOW_RANK_LSAN_OPTIONS ?= $(LSAN_OPTIONS):detect_leaks=0
sanitize: setup
	@cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=Release -DFEASIFLOW_SANITIZE=ON -DFEASIFLOW_BENCH=OFF $(CMAKE_FLAGS) >/dev/null
	@cmake --build build-sanitize -j $(JOBS)
	@cd build-sanitize && ctest --output-on-failure -j $(JOBS) -E '^Packaging\.'

# The libFuzzer harnesses of tests/fuzz (clang), each fuzzed for FUZZ_SECONDS (scripts/fuzz).
fuzz: setup
	@FUZZ_SECONDS=$(FUZZ_SECONDS) FUZZ_JOBS=$(JOBS) bash scripts/fuzz

clean:
	rm -rf $(BUILD) build-sanitize build-fuzz
