# Thin wrapper: every target installs missing Debian packages, configures CMake into
# build/ and builds. The real build is CMakeLists.txt.
BUILD ?= build
JOBS  ?= 2
BUILD_TYPE ?= Release

.PHONY: all deps configure build test demo bench fuzz test-slurm test-sanitize clean

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) >/dev/null

build: configure
	@cmake --build $(BUILD) -j$(JOBS) -- --no-print-directory

test: build
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS) --timeout 900

demo: build
	@bash scripts/demo.sh $(BUILD)

bench: build
	@$(BUILD)/biped_bench --benchmark_min_time=0.2

# libFuzzer targets (clang); crashes land in build-fuzz/crashes/. The budget per target is
# FUZZ_SECONDS (default 60), e.g. make fuzz FUZZ_SECONDS=600; executions per reader are
# printed and written to build-fuzz/fuzz-stats.tsv.
# FUZZ_RUNS=N stops a target after N executions (make fuzz FUZZ_SECONDS=3600 FUZZ_RUNS=1000000).
FUZZ_SECONDS ?= 60
FUZZ_RUNS ?= 0
fuzz: deps
	@FUZZ_RUNS=$(FUZZ_RUNS) scripts/fuzz.sh $(FUZZ_SECONDS)

# A sweep as a Slurm job array on a one-node Slurm started here (Debian's slurm-wlm and
# munge, installed if missing), merged with --collect and compared byte for byte with
# the local run. Not part of `make test` (it installs and starts daemons).
test-slurm: build
	@bash scripts/test-slurm.sh

# The whole suite under AddressSanitizer and UndefinedBehaviorSanitizer (but FuzzSmoke,
# its own clang build, and InstallExamples, which links a consumer against the installed,
# instrumented libraries without the sanitizer runtime).
test-sanitize: deps
	@cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBIPED_SANITIZE=ON >/dev/null
	@cmake --build build-asan -j$(JOBS)
	@cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --output-on-failure -j$(JOBS) --timeout 1800 -E 'FuzzSmoke|InstallExamples'

clean:
	rm -rf $(BUILD)
