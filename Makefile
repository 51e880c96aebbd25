SHELL := /bin/bash
# The two commands of the README, and the rest of the workflow. Every target installs missing
# Debian packages (scripts/install-deps), configures and builds first.
BUILD ?= build
JOBS ?= $(shell nproc)
DEMCAL := $(BUILD)/bin/demcal

.PHONY: all deps configure build replicate test test-long bench bench-peers clean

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
	@mkdir -p reports/verification
	set -o pipefail; $(DEMCAL) verify --out reports/verification | tee reports/verification/verify.txt
	$(DEMCAL) replicate --threads $(JOBS) --out reports/replication

# The CI tier: everything but the long tests.
test: build
	cd $(BUILD) && ctest -LE long --output-on-failure -j $(JOBS)

test-long: build
	cd $(BUILD) && ctest -L long --output-on-failure -j $(JOBS)

bench: build
	$(DEMCAL) bench --out $(BUILD)/bench

# LAMMPS and LIGGGHTS beside demcal on scenes A, B, C (installs them when missing; docs/peers.md).
bench-peers:
	scripts/bench-peers

clean:
	rm -rf $(BUILD)
