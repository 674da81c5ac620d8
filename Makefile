# Thin wrapper: every target installs missing Debian packages, configures CMake into
# build/ and builds. The real build is CMakeLists.txt.
BUILD ?= build
JOBS  ?= 2
BUILD_TYPE ?= Release

.PHONY: all deps configure build test demo bench clean

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) >/dev/null

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS) --timeout 900

demo: build
	@bash scripts/demo.sh $(BUILD)

bench: build
	@$(BUILD)/biped_bench --benchmark_min_time=0.2

clean:
	rm -rf $(BUILD)
