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

# The main job on its embedded default configuration: the engine's full verification, the
# simulated Table 2 (both fidelities), its calibration and the slope with the calibrated
# table, written to reports/ (the replication report of issue 6 will tie them together).
replicate: build
	@mkdir -p reports/verification
	set -o pipefail; $(DEMCAL) verify --out reports/verification | tee reports/verification/verify.txt
	$(DEMCAL) tilt --fidelity both --out reports/tilt
	$(DEMCAL) calibrate --holdout --geometry-study --out reports/calibration
	$(DEMCAL) calibrate --method all --fidelity quasistatic --out reports/calibration-methods
	$(DEMCAL) slope --threads $(JOBS) --out reports/slope

# The CI tier: everything but the long tests.
test: build
	cd $(BUILD) && ctest -LE long --output-on-failure -j $(JOBS)

test-long: build
	cd $(BUILD) && ctest -L long --output-on-failure -j $(JOBS)

bench: build
	$(DEMCAL) bench --out $(BUILD)/bench

# LAMMPS side by side on scene A (installs the Debian package lammps when missing).
bench-peers: build
	@scripts/install-deps --peers
	$(DEMCAL) bench --scene A --no-scaling --lammps --out $(BUILD)/bench-peers

clean:
	rm -rf $(BUILD)
