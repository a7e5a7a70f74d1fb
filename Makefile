# remora's front door: build, test, deps, bench and fuzz. Every target installs its Debian
# packages first (only those missing). What the study runs and generates (reproduce, campaigns,
# figures, report and the side studies) is study/study.mk, included at the end.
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
	libcli11-dev python3-h5py python3-numpy python3-matplotlib python3-yt python3-pytest

.PHONY: all deps configure build test bench vectorisation fuzz clean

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

clean:
	rm -rf $(BUILD_DIR)

include study/study.mk
