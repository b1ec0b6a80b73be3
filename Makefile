# uavrecon: the two commands a new machine needs are `make demo` and `make test`.
BUILD_DIR ?= build
JOBS ?= 2
CMAKE_FLAGS ?=
CLI := $(BUILD_DIR)/client/uavrecon

.PHONY: all deps configure build test demo bench format clean

all: build

deps:
	bash deploy/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release \
	  -DUAVRECON_BUILD_TESTS=ON -DUAVRECON_BUILD_BENCH=ON $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

# Until the mission runner exists, the demo shows the mission spec tool: the default spec
# (the thesis's Table 5.3 experiment), validated.
demo: build
	$(CLI) spec default | $(CLI) spec validate - > $(BUILD_DIR)/demo-spec.json
	@echo "default mission spec validated; filled spec written to $(BUILD_DIR)/demo-spec.json"

# Every benchmark program, one core each, medians over repeats.
bench: build
	@set -e; for b in $$(find $(BUILD_DIR)/bench -maxdepth 1 -type f -executable -name '*_bench' | sort); do \
	  echo "== $$b"; taskset -c 0 $$b --benchmark_repetitions=5 --benchmark_report_aggregates_only=true; \
	done

format:
	git ls-files '*.cc' '*.h' '*.proto' | xargs clang-format -i

clean:
	rm -rf $(BUILD_DIR)
