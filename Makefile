# Entry points. `make demo` and `make test` run on a fresh machine (as root): they
# build or reuse the Debian 13 runtime (containers/build-root) and run inside it.
# Inside an image (Containerfile / Apptainer) call the *-inside targets directly.
.PHONY: demo quick test build build-inside test-inside demo-inside quick-inside shell clean bench-venv bench-venv-inside paper-figures paper-figures-inside

demo:
	containers/host-deps
	containers/run make demo-inside

quick:
	containers/host-deps
	containers/run make quick-inside

test:
	containers/host-deps
	containers/run make test-inside

build:
	containers/host-deps
	containers/run make build-inside

# every figure and the report of the paper campaign from the committed records (no simulation)
paper-figures:
	containers/host-deps
	containers/run make paper-figures-inside

shell:
	containers/host-deps
	containers/run bash

# lbmpy for bench/bench_lbm.py's comparison (pinned: bench/requirements-lbmpy.txt) in a venv
# build/bench-venv on top of the runtime's packages; then
#   containers/run build/bench-venv/bin/python bench/bench_lbm.py
# The host's CA bundle is passed to pip (networks with a TLS-inspecting proxy).
bench-venv:
	containers/host-deps
	mkdir -p build && cp /etc/ssl/certs/ca-certificates.crt build/host-ca.crt
	IMMERSED_NETWORK=1 containers/run make bench-venv-inside

bench-venv-inside:
	python3 -m venv --system-site-packages build/bench-venv
	build/bench-venv/bin/pip install $(if $(wildcard build/host-ca.crt),--cert build/host-ca.crt) -r bench/requirements-lbmpy.txt

BUILD ?= build
JOBS ?= 2

# $(call cmake_build,DIR,EXTRA CMAKE OPTIONS): configure (log kept in DIR) and build
define cmake_build
	@mkdir -p $(1)
	cmake -S plugins -B $(1) -G Ninja -DCMAKE_BUILD_TYPE=Release $(2) > $(1)/configure.log 2>&1 \
	  || { tail -n 30 $(1)/configure.log; exit 1; }
	cmake --build $(1) -j $(JOBS)
endef

# the CMake plugins (LBM core, YADE, LIGGGHTS) and the OpenFOAM solver DPMFoamLayered (wmake
# against the runtime's v1912 tree: plugins/openfoam/build.sh -> $(BUILD)/openfoam/bin)
build-inside:
	$(call cmake_build,$(BUILD),)
	plugins/openfoam/build.sh $(BUILD) $(JOBS)

test-inside: build-inside test-single-inside
	python -m pytest tests

# the LBM core's validation suite on the single-precision build (CMake LBM_SINGLE=ON: float
# populations; round-off tolerances scaled by immersed/lbmcases.ROUNDOFF)
test-single-inside:
	$(call cmake_build,$(BUILD)-single,-DLBM_SINGLE=ON -DLBM_BUILD_YADE=OFF -DLBM_BUILD_LIGGGHTS=OFF)
	PYTHONPATH=$(CURDIR)/$(BUILD)-single/python:$(PYTHONPATH) python -m pytest -p no:cacheprovider tests/lbm

demo-inside: build-inside
	snakemake -c $(JOBS) --configfile workflow/config/smoke.yaml

quick-inside: build-inside
	snakemake -c $(JOBS) --configfile workflow/config/quick.yaml

# the records of the campaign's set-up (records/paper/grid/*_eta0.0025_c6_rs0.03) -> results/paper/
paper-figures-inside: build-inside
	python -m immersed.records_tree --records records/paper/grid --set-up eta0.0025_c6_rs0.03 \
	  --beds records/paper/beds_seed1 --repose records/paper/repose --base workflow/config/paper.yaml \
	  --config results/paper-records.yaml \
	  $(if $(wildcard records/paper/liggghts/nu*),--backend-records liggghts=records/paper/liggghts) \
	  $(if $(wildcard records/paper/openfoam/nu*),--backend-records openfoam=records/paper/openfoam) \
	  $(if $(wildcard records/paper/scaling/nu*),--scaling records/paper/scaling) \
	  $(if $(wildcard records/paper/dry/nu*),--dry records/paper/dry)
	snakemake -c $(JOBS) --configfile results/paper-records.yaml
	# numerical checks: each check record against its baseline (records/paper/checks/pairs.yaml)
	python -m postproc.checks records/paper/checks/pairs.yaml --out results/paper/checks/checks

clean:
	rm -rf build build.configure.log
