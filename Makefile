SHELL := /bin/bash
# The two commands of the README, and the rest of the workflow. Every target installs missing
# Debian packages (scripts/install-deps), configures and builds first.
BUILD ?= build
JOBS ?= $(shell nproc)
DEMCAL := $(BUILD)/bin/demcal

.PHONY: all deps configure build replicate test test-long bench bench-peers clean \
        sanitize-deps configure-sanitize build-sanitize test-sanitize fuzz fuzz-smoke

all: build

deps:
	@scripts/install-deps

configure: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# The main job on its embedded default configuration: the engine's full verification, then
# `demcal replicate` (tilt -> calibrate -> tilt -> slope -> LEM, speed-accuracy studies, the
# stability map) writing reports/replication/REPORT.md. Unchanged stages are not recomputed.
replicate: build
	$(DEMCAL) verify --out reports/verification
	$(DEMCAL) replicate --threads $(JOBS) --out reports/replication

# ctest runs JOBS tests at once, each with up to JOBS threads: OpenMP threads that spin while
# they wait would take the cores from the other tests (a 2-thread test ran 25x slower beside
# another on 2 cores), so the tests' threads sleep instead (results are the same).
TEST_ENV := OMP_WAIT_POLICY=PASSIVE

# The CI tier: everything but the long tests.
test: build
	cd $(BUILD) && $(TEST_ENV) ctest -LE long --output-on-failure -j $(JOBS)

test-long: build
	cd $(BUILD) && $(TEST_ENV) ctest -L long --output-on-failure -j $(JOBS)

bench: build
	$(DEMCAL) bench --out $(BUILD)/bench

# LAMMPS and LIGGGHTS beside demcal on scenes A, B, C (installs them when missing; docs/peers.md).
bench-peers:
	scripts/bench-peers

# Reliability (docs/reliability.md): one clang build in $(ASAN_BUILD) with ASan + UBSan at -O1
# and libFuzzer coverage serves both the sanitized test tier and the fuzz targets.
ASAN_BUILD ?= build-asan
# Left out of the sanitized tier (docs/reliability.md says why, with the times):
#   the quick replication      235 s under ASan (130 s in Release), longer than the rest of the tier;
#                              its stages run in their own tests
#   the material recovery      64 s under ASan (16 s in Release); the calibration's code stays
#                              under the sanitizers through the material-file, biaxial, shear tests
#   *_NOT_BUILT                the long tier's executables, not built here
SANITIZE_EXCLUDE ?= ^Cli\.QuickReplicationWritesEverySectionAndResumes$$|^MaterialCalibration\.RecoversKnownSpringsAndSolvesItsSurfaceFromTheirOwnTargets$$|_NOT_BUILT$$
SANITIZE_OPTIONS := halt_on_error=1:check_initialization_order=1:strict_init_order=1
# Leaks are checked everywhere but in the processes that mpirun starts (mca_base_env_list sets
# their environment): OpenMPI 4.1 leaves what MPI_Init allocated in components it unloads at
# MPI_Finalize, frames that no suppression can name (docs/reliability.md).
SANITIZE_ENV := ASAN_OPTIONS=$(SANITIZE_OPTIONS):detect_leaks=1 \
  OMPI_MCA_mca_base_env_list='ASAN_OPTIONS=$(SANITIZE_OPTIONS):detect_leaks=0' \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 OMP_WAIT_POLICY=passive \
  ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer
# make fuzz: seconds per target (the CI runs a fixed count instead: fuzz_run.* in ctest).
FUZZ_SECONDS ?= 60
FUZZ_TARGETS = $(shell sed -n '/^set(DEMCAL_FUZZ_TARGETS/,/)/p' fuzz/CMakeLists.txt | tr -d '()' | sed 's/set//; s/DEMCAL_FUZZ_TARGETS//')

sanitize-deps: deps
	@scripts/install-sanitizer-deps

configure-sanitize: sanitize-deps
	@cmake -S . -B $(ASAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Sanitize -DCMAKE_C_COMPILER=clang-14 \
	  -DCMAKE_CXX_COMPILER=clang++-14 -DDEMCAL_SANITIZE=ON -DDEMCAL_FUZZ=ON -DDEMCAL_BUILD_BENCH=OFF >/dev/null

build-sanitize: configure-sanitize
	@cmake --build $(ASAN_BUILD) -j $(JOBS)

# The CI's second tier: the fast tier (with the fuzz replays and a 2000-run libFuzzer pass per
# target) under the sanitizers, then a few command lines under them.
test-sanitize: build-sanitize
	cd $(ASAN_BUILD) && $(TEST_ENV) $(SANITIZE_ENV) ctest -LE long -E '$(SANITIZE_EXCLUDE)' --output-on-failure -j $(JOBS)
	$(SANITIZE_ENV) scripts/sanitize-cli $(ASAN_BUILD)

# The fixed-count fuzz runs alone.
fuzz-smoke: build-sanitize
	cd $(ASAN_BUILD) && $(SANITIZE_ENV) ctest -L '^fuzz$$' --output-on-failure -j $(JOBS)

# Each target for FUZZ_SECONDS, its corpus kept in $(ASAN_BUILD)/fuzz/long/ between runs.
fuzz: configure-sanitize
	@cmake --build $(ASAN_BUILD) -j $(JOBS) --target fuzz_targets
	@mkdir -p $(ASAN_BUILD)/fuzz/long
	@for t in $(FUZZ_TARGETS); do \
	  log=$(ASAN_BUILD)/fuzz/long/$$t.log; \
	  $(SANITIZE_ENV) fuzz/run-fuzzer $(ASAN_BUILD)/bin/fuzz_$$t $$t $(ASAN_BUILD)/fuzz/long \
	    -max_total_time=$(FUZZ_SECONDS) >$$log 2>&1 || { tail -n 60 $$log; exit 1; }; \
	  echo "fuzz $$t: $$(grep -o 'stat::number_of_executed_units: [0-9]*' $$log | grep -o '[0-9]*$$') executions in $(FUZZ_SECONDS) s, \
	    $$(ls $(ASAN_BUILD)/fuzz/long/corpus/$$t | wc -l) corpus inputs, no finding"; \
	done

clean:
	rm -rf $(BUILD)
