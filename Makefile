# remora's front door. Every target installs its Debian packages first (only those missing).
BUILD_DIR ?= build
JOBS ?= 2
CMAKE_FLAGS ?=
# CI builds with warnings as errors.
ifdef CI
CMAKE_FLAGS += -DREMORA_WERROR=ON
endif
# The sanitized and the fuzz builds check code rather than time it: -O1 (what ASan's and
# libFuzzer's documentation suggest) and line tables only, which keep every report's file and
# line, at about two thirds of RelWithDebInfo's -O2 -g compile time.
CHECK_BUILD_FLAGS := '-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG' \
	'-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG'
# SANITIZE=1: AddressSanitizer and UndefinedBehaviorSanitizer in their own build directory;
# `make test SANITIZE=1` runs the unit tests and a short drag scene there.
ifdef SANITIZE
BUILD_DIR := build-sanitize
CMAKE_FLAGS += -DREMORA_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo $(CHECK_BUILD_FLAGS)
BUILD_TARGETS := --target unit_tests solver
endif

DEBIAN_PACKAGES := cmake ninja-build g++ pkg-config libhdf5-dev libfftw3-dev libeigen3-dev \
	nlohmann-json3-dev libsqlite3-dev libgtest-dev libbenchmark-dev libvalijson-dev \
	libcli11-dev python3-h5py python3-numpy python3-matplotlib python3-yt

.PHONY: all deps configure build test bench vectorisation speed time-steps estimators scheme-space \
	clump-heating fuzz reproduce campaigns figures report clean

all: build

deps:
	@missing=$$(for p in $(DEBIAN_PACKAGES); do \
		dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; \
	done); \
	if [ -n "$$missing" ]; then \
		echo "Installing Debian packages:" $$missing; \
		if [ "$$(id -u)" -ne 0 ]; then SUDO=sudo; fi; \
		$$SUDO apt-get update -q && $$SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q $$missing; \
	fi

configure: deps
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS) $(BUILD_TARGETS)

test: build
ifdef SANITIZE
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) -L unit
	rm -rf $(BUILD_DIR)/small_drag
	REMORA_GLASS_CACHE=$(BUILD_DIR)/glass $(BUILD_DIR)/solver/solver run \
		tests/fixtures/small_drag_scene.json --out $(BUILD_DIR)/small_drag --quiet
else
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)
endif

bench: build
	OMP_PROC_BIND=close $(BUILD_DIR)/bench/hydro_bench --benchmark_counters_tabular=true

# libFuzzer (fuzz/README.md): each of the four targets replays the committed seed corpus (the
# scene and campaign readers also the shipped scenes, specs and fixtures), then fuzzes for
# FUZZ_SECONDS (0: replay only), or, with FUZZ_RUNS=N, for N inputs from a fixed seed, the same
# every time (what CI runs). FUZZ_RUNS_<target> (scene, campaign_spec, ic_file, result_ingest)
# sets one target's count in place of FUZZ_RUNS: the last two write an HDF5 file or a database
# for every input, 10 to 30 times slower than the readers. Clang builds into build-fuzz/,
# where new inputs and crashes go.
FUZZ_SECONDS ?= 60
FUZZ_BUILD := build-fuzz
fuzz_runs = $(or $(FUZZ_RUNS_$(1)),$(FUZZ_RUNS))
fuzz_length = $(if $(call fuzz_runs,$(1)),-runs=$(call fuzz_runs,$(1)) -seed=1,\
	$(if $(filter 0,$(FUZZ_SECONDS)),-runs=0,-max_total_time=$(FUZZ_SECONDS)))
fuzz_options = -timeout=20 -rss_limit_mb=4096 -artifact_prefix=$(FUZZ_BUILD)/crashes/ \
	$(call fuzz_length,$(1))
fuzz: DEBIAN_PACKAGES += clang libclang-rt-14-dev libomp-dev
fuzz: deps
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
		$(CHECK_BUILD_FLAGS) -DREMORA_FUZZ=ON -DREMORA_NATIVE=OFF
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target scene_fuzzer campaign_spec_fuzzer \
		ic_file_fuzzer result_ingest_fuzzer
	mkdir -p $(FUZZ_BUILD)/crashes $(addprefix $(FUZZ_BUILD)/corpus/,scene campaign ic_file result)
	$(FUZZ_BUILD)/fuzz/scene_fuzzer $(call fuzz_options,scene) $(FUZZ_BUILD)/corpus/scene \
		fuzz/corpus/scene solver/scenes tests/fixtures
	$(FUZZ_BUILD)/fuzz/campaign_spec_fuzzer $(call fuzz_options,campaign_spec) \
		$(FUZZ_BUILD)/corpus/campaign fuzz/corpus/campaign study/campaigns tests/fixtures/campaigns
	$(FUZZ_BUILD)/fuzz/ic_file_fuzzer $(call fuzz_options,ic_file) $(FUZZ_BUILD)/corpus/ic_file \
		fuzz/corpus/ic_file
	$(FUZZ_BUILD)/fuzz/result_ingest_fuzzer $(call fuzz_options,result_ingest) \
		$(FUZZ_BUILD)/corpus/result fuzz/corpus/result

# GCC's report of which loops of the step's hot files vectorised.
vectorisation: build
	bench/vectorisation_report.sh $(BUILD_DIR) results/vectorisation.md

# The main job: the Sod check, every campaign of the study (study/campaigns/), the tables, the
# figures and the report, all from scratch into results/ (the database and runs stay out of
# git). QUICK=1 runs one seed and three Mach points per medium into results/quick/ instead.
PYTHON := /usr/bin/python3
CAMPAIGN := $(BUILD_DIR)/campaign/campaign
# Each campaign of the study runs under the study's h rule (neighbour_count), and those the
# report's "The smoothing-length rule" compares also under the kernel-weighted count, through
# their *_weighted_count twins (study/campaigns/, "extends").
RULE_CAMPAIGNS := table2 table3 mach_scan symmetrisation symmetrisation_free clump_profile
STUDY_CAMPAIGNS := $(foreach spec,$(RULE_CAMPAIGNS),$(spec) $(spec)_weighted_count) scheme_choices
ifdef QUICK
RESULTS := results/quick
ONLY_table2 := --only 'seed=[1]'
ONLY_table3 := --only 'seed=[1]'
ONLY_clump_profile := --only 'seed=[1]'
ONLY_mach_scan := --only 'mach_number=[0.33,1.0,2.0]'
else
RESULTS := results
endif
DATABASE := $(RESULTS)/remora.sqlite
SCHEME_SPACE_DATABASE := results/scheme_space/remora.sqlite

reproduce: build
	@start=$$(date +%s); \
	$(MAKE) --no-print-directory campaigns figures report && \
	echo "make reproduce$(if $(QUICK), QUICK=1): $$(( $$(date +%s) - start )) s wall" | \
		tee $(RESULTS)/reproduce_time.txt

campaigns: build
	mkdir -p $(RESULTS)/runs
	$(BUILD_DIR)/solver/solver run solver/scenes/sod.json --out $(RESULTS)/runs/sod --overwrite --quiet
	$(foreach spec,$(STUDY_CAMPAIGNS),$(CAMPAIGN) --db $(DATABASE) run $(spec).json \
		$(ONLY_$(spec:_weighted_count=)) &&) true
	$(foreach table,table2 table3 table2_weighted_count table3_weighted_count,\
		$(CAMPAIGN) --db $(DATABASE) table $(table).json --csv $(RESULTS)/$(table).csv &&) true

figures: deps
	$(PYTHON) results/scripts/figures.py --db $(DATABASE) --out $(RESULTS)/figures

report: deps
	$(PYTHON) results/scripts/report.py --db $(DATABASE) --figures $(RESULTS)/figures \
		--out $(RESULTS)/REPORT.md --scheme-db $(SCHEME_SPACE_DATABASE)
ifdef QUICK
	if [ -f results/remora.sqlite ]; then $(PYTHON) results/scripts/compare.py \
		--full results/remora.sqlite --quick $(DATABASE) --out $(RESULTS)/COMPARISON.md; fi
endif

# Speed against error (issue 7): Tables 2 and 3 at one seed (their campaign wall time is the
# throughput figure), the Mach 1 cell and the Sod tube over the scheme's cost settings, into
# results/speed/; results/speed_vs_error.md and its figure are generated from that database.
SPEED_DATABASE := results/speed/remora.sqlite
speed: build
	mkdir -p results/speed
	$(CAMPAIGN) --db $(SPEED_DATABASE) run table2.json --only 'seed=[1]' --quiet
	$(CAMPAIGN) --db $(SPEED_DATABASE) run table3.json --only 'seed=[1]' --quiet
	$(CAMPAIGN) --db $(SPEED_DATABASE) run speed_drag.json --quiet
	$(CAMPAIGN) --db $(SPEED_DATABASE) run speed_sod.json --quiet
	$(PYTHON) results/scripts/speed_vs_error.py --db $(SPEED_DATABASE) \
		--out results/speed_vs_error.md --figures results/figures

# Individual against global time steps (issue 7): the Table 2 x1 cells, the Sedov blast and
# the Sod tube, one job at a time, into results/time_steps/; results/time_steps.md from it.
TIME_STEPS_DATABASE := results/time_steps/remora.sqlite
time-steps: build
	mkdir -p results/time_steps
	$(CAMPAIGN) --db $(TIME_STEPS_DATABASE) run time_steps.json --quiet
	$(CAMPAIGN) --db $(TIME_STEPS_DATABASE) run time_steps_sedov.json --quiet
	$(CAMPAIGN) --db $(TIME_STEPS_DATABASE) run time_steps_sod.json --quiet
	$(PYTHON) results/scripts/time_steps_report.py --db $(TIME_STEPS_DATABASE) \
		--out results/time_steps.md

# R_eff by estimator and the spread of realisations (issue 9): the Table 2 x1 cells over seeds
# (new glass and clump) and over clump positions in the same glass, into results/estimators/;
# results/estimators.md from it.
ESTIMATORS_DATABASE := results/estimators/remora.sqlite
estimators: build
	mkdir -p results/estimators
	$(CAMPAIGN) --db $(ESTIMATORS_DATABASE) run table2.json --only 'n_hot_factor=[1]' --quiet
	$(CAMPAIGN) --db $(ESTIMATORS_DATABASE) run clump_positions.json --quiet
	$(PYTHON) results/scripts/estimators_report.py --db $(ESTIMATORS_DATABASE) \
		--out results/estimators.md

# What sets the drag (issue 10): each scheme switch alone in the three x1 regimes at three clump
# positions, the two most influential crossed, and the paper's 18 cells for the paper's default
# and the combination closest to the paper, into results/scheme_space/; results/scheme_space.md
# and its tornado chart from it, and the same section into REPORT.md.
scheme-space: build
	mkdir -p results/scheme_space
	$(CAMPAIGN) --db $(SCHEME_SPACE_DATABASE) run scheme_space.json --quiet
	$(CAMPAIGN) --db $(SCHEME_SPACE_DATABASE) run scheme_space_cross.json --quiet
	$(CAMPAIGN) --db $(SCHEME_SPACE_DATABASE) run scheme_space_tables.json --quiet
	$(PYTHON) results/scripts/scheme_space.py --db $(SCHEME_SPACE_DATABASE) \
		--out results/scheme_space.md --figures results/figures --report results/REPORT.md

# The clump's temperature and size under each clump preparation, the first 0.6 Gyr of the
# Mach 1 cell (issue 10: why phase decoupling is also run with the floor).
clump-heating: build
	$(PYTHON) results/scripts/clump_heating.py --solver $(BUILD_DIR)/solver/solver \
		--out results/clump_heating.md

clean:
	rm -rf $(BUILD_DIR)
