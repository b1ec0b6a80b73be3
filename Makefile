# uavrecon: the two commands a new machine needs are `make demo` and `make test`.
BUILD_DIR ?= build
JOBS ?= 2
CMAKE_FLAGS ?=
CLI := $(BUILD_DIR)/client/uavrecon

.PHONY: all deps configure build web test demo bench format clean container-test slurm-test fuzz test-sanitize test-tsan

all: build

deps:
	bash deploy/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release \
	  -DUAVRECON_BUILD_TESTS=ON -DUAVRECON_BUILD_BENCH=ON $(CMAKE_FLAGS)

build: configure web
	cmake --build $(BUILD_DIR) -j $(JOBS)

# The web viewer's npm packages (three.js, playwright-core for its tests), three.js copied into
# web/vendor/ where the server serves it. npm ci runs only when the lock file changed.
web: deps
	@if [ ! -f web/node_modules/.package-lock.json ] || [ web/package-lock.json -nt web/node_modules/.package-lock.json ]; then \
	  npm ci --prefix web --no-audit --no-fund; fi
	node web/scripts/vendor.mjs

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

# The reference experiment: the thesis's proposed method with the default spec (Table 5.3, with
# the size-free first flight of issue 18), then the 10-rotation helix baseline (Table 5.1), then
# both side by side.
DEMO_DIR := $(BUILD_DIR)/demo
demo: build
	@mkdir -p $(DEMO_DIR)
	$(CLI) spec default > $(DEMO_DIR)/spec.json
	$(CLI) run --spec $(DEMO_DIR)/spec.json --out $(DEMO_DIR)/density-nbv
	$(CLI) run --spec $(DEMO_DIR)/spec.json --planner helix --out $(DEMO_DIR)/helix
	$(CLI) compare $(DEMO_DIR)/density-nbv $(DEMO_DIR)/helix
	@echo "result folders: $(DEMO_DIR)/density-nbv and $(DEMO_DIR)/helix (cloud.ply, trajectories, metrics.csv, nbvs.csv, summary.json)"
	@echo "to see both missions in the web viewer:"
	@echo "  $(BUILD_DIR)/server/uavrecon-server --data-dir $(DEMO_DIR)/server-data --import $(DEMO_DIR)/density-nbv --import $(DEMO_DIR)/helix"
	@echo "  then open http://127.0.0.1:8080/mission.html?id=density-nbv and http://127.0.0.1:8080/compare.html?a=density-nbv&b=helix"

# Every benchmark program, one core each, medians over repeats; then the reference mission
# (bench/mission_bench.cc: its first 150 sim s, ~2.5 min each at today's speed) three times on
# one core with one thread and three times on two cores with two.
bench: build
	@set -e; for b in $$(find $(BUILD_DIR)/bench -maxdepth 1 -type f -executable -name '*_bench' ! -name mission_bench | sort); do \
	  echo "== $$b"; taskset -c 0 $$b --benchmark_repetitions=5 --benchmark_report_aggregates_only=true; \
	done
	@echo "== $(BUILD_DIR)/bench/mission_bench, one thread on core 0"
	@taskset -c 0 $(BUILD_DIR)/bench/mission_bench --benchmark_repetitions=3 \
	  --benchmark_report_aggregates_only=true --benchmark_filter='BM_ReferenceMission/threads:1/'
	@echo "== $(BUILD_DIR)/bench/mission_bench, two threads on two cores"
	@taskset -c 0,1 $(BUILD_DIR)/bench/mission_bench --benchmark_repetitions=3 \
	  --benchmark_report_aggregates_only=true --benchmark_filter='BM_ReferenceMission/threads:2/'

# The container image (deploy/Dockerfile) built with podman and used from the outside by this
# tree's CLI: deploy/container-test.sh. Slow (the image build compiles everything on 2 cores),
# so it is not part of `make test`. Needs root or sudo.
container-test: configure
	cmake --build $(BUILD_DIR) -j $(JOBS) --target uavrecon
	bash deploy/container-test.sh $(CLI)

# A sweep through a real single-node Slurm (start-cluster.sh installs slurm-wlm and munge),
# checked against the same sweep run by the server. Minutes, root: not part of `make test`.
slurm-test: build
	bash deploy/slurm/slurm-test.sh

format:
	git ls-files '*.cc' '*.h' '*.proto' | xargs clang-format -i

clean:
	rm -rf $(BUILD_DIR)

# Coverage-guided fuzzing of what clients send (fuzz/): a clang build with libFuzzer, ASan and
# UBSan in $(FUZZ_BUILD_DIR), each target run for FUZZ_SECONDS on a copy of its seed corpus.
# `make test` runs the same targets briefly and deterministically without libFuzzer.
FUZZ_BUILD_DIR ?= build-fuzz
FUZZ_SECONDS ?= 120
FUZZERS := spec_json_fuzzer http_input_fuzzer result_import_fuzzer planner_answer_fuzzer
fuzz: deps
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DUAVRECON_LIBFUZZER=ON -DUAVRECON_BUILD_TESTS=OFF -DUAVRECON_BUILD_BENCH=OFF $(CMAKE_FLAGS)
	cmake --build $(FUZZ_BUILD_DIR) -j $(JOBS) --target $(FUZZERS)
	@set -e; for f in $(FUZZERS); do \
	  mkdir -p $(FUZZ_BUILD_DIR)/corpus/$$f && cp -n fuzz/corpus/$$f/* $(FUZZ_BUILD_DIR)/corpus/$$f/; \
	  echo "== $$f for $(FUZZ_SECONDS) s"; \
	  $(FUZZ_BUILD_DIR)/fuzz/$$f -max_total_time=$(FUZZ_SECONDS) -max_len=1048576 -timeout=10 \
	    -artifact_prefix=$(FUZZ_BUILD_DIR)/ $(FUZZ_BUILD_DIR)/corpus/$$f; \
	done

# The service, storage and parser tests, and the fuzz replays, under AddressSanitizer and
# UBSan in $(SANITIZE_BUILD_DIR) (a build of its own: every library is instrumented). Slow to
# build (the server tests link the whole simulator), so not part of `make test`.
SANITIZE_BUILD_DIR ?= build-sanitize
SANITIZE_TARGETS := uavrecon_storage_test uavrecon_proto_test uavrecon_sim_spec_test uavrecon_server_test \
  uavrecon_server_http_test uavrecon_server_auth_test uavrecon_base_test $(FUZZERS)
test-sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DUAVRECON_SANITIZE=address,undefined \
	  -DUAVRECON_BUILD_TESTS=ON -DUAVRECON_BUILD_BENCH=OFF $(CMAKE_FLAGS)
	cmake --build $(SANITIZE_BUILD_DIR) -j $(JOBS) --target $(SANITIZE_TARGETS)
	@set -e; for t in $(SANITIZE_TARGETS); do \
	  bin=$$(find $(SANITIZE_BUILD_DIR) -name $$t -type f -executable | head -1); echo "== $$bin"; \
	  case $$t in *_fuzzer) $$bin -runs=20000 fuzz/corpus/$$t ;; \
	    *) LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp $$bin --gtest_brief=1 ;; esac; \
	done
	$(MAKE) test-tsan

# The server's threaded tests (worker pool, watch fan-out, event streams, the HTTP face's
# connection loop, missions with two threads, the dense-model lane, the shared stereo images)
# under ThreadSanitizer, in a build of its own.
# tests/tsan.supp silences reports inside Debian's uninstrumented absl, gRPC and protobuf.
TSAN_BUILD_DIR ?= build-tsan
TSAN_TARGETS := uavrecon_server_test uavrecon_server_http_test uavrecon_sim_mission_test \
  uavrecon_sim_mission_job_lane_test uavrecon_sim_mission_two_threads_test \
  uavrecon_sim_mission_image_work_test
test-tsan: deps
	cmake -S . -B $(TSAN_BUILD_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DUAVRECON_SANITIZE=thread \
	  -DUAVRECON_BUILD_TESTS=ON -DUAVRECON_BUILD_BENCH=OFF $(CMAKE_FLAGS)
	cmake --build $(TSAN_BUILD_DIR) -j $(JOBS) --target $(TSAN_TARGETS)
	@set -e; for t in $(TSAN_TARGETS); do \
	  bin=$$(find $(TSAN_BUILD_DIR) -name $$t -type f -executable | head -1); echo "== $$bin"; \
	  case $$t in uavrecon_sim_mission_test) filter=MissionRunnerPipelineTest.* ;; \
	    uavrecon_sim_mission_two_threads_test) filter=TwoThreadsTest.TheDensePlannerMap* ;; *) filter=* ;; esac; \
	  TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$(CURDIR)/tests/tsan.supp" \
	    $$bin --gtest_brief=1 --gtest_filter="$$filter"; \
	done
