# The study as data: which campaigns make which tables, figures and documents, included by the
# top-level Makefile (which defines BUILD_DIR, JOBS, deps and build). Campaigns are named bare
# (`table2.json`): the campaign binary finds them among the study's specs. The scripts are in
# study/; what they write is in results/.
.PHONY: reproduce campaigns figures report speed time-steps estimators scheme-space clump-heating \
	convergence

PYTHON := /usr/bin/python3
CAMPAIGN := $(BUILD_DIR)/campaign/campaign
STUDY := study

# The main job: the Sod check, every campaign of the study, the tables, the figures and the
# report, all from scratch into results/ (the database and runs stay out of git). QUICK=1 runs
# one seed and three Mach points per medium into results/quick/ instead.
# Each campaign of the study runs under the study's h rule (neighbour_count), and those the
# report's "The smoothing-length rule" compares also under the kernel-weighted count, through
# their *_weighted_count twins ("extends").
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
FIGURES := $(RESULTS)/figures
SCHEME_SPACE_DATABASE := results/scheme_space/remora.sqlite
CONVERGENCE_DATABASE := results/convergence/remora.sqlite

# The wall time after the build goes to reproduce_time.txt; the start is kept in a file, not
# on the $(MAKE) line, so that `make -n reproduce` (which runs that line) writes nothing.
REPRODUCE_START := $(RESULTS)/.reproduce_start
reproduce: build
	@mkdir -p $(RESULTS) && date +%s > $(REPRODUCE_START)
	$(MAKE) --no-print-directory campaigns figures report
	@echo "make reproduce$(if $(QUICK), QUICK=1): $$(( $$(date +%s) - $$(cat $(REPRODUCE_START)) )) s wall" | \
		tee $(RESULTS)/reproduce_time.txt && rm $(REPRODUCE_START)

campaigns: build
	mkdir -p $(RESULTS)/runs
	$(BUILD_DIR)/solver/solver run solver/scenes/sod.json --out $(RESULTS)/runs/sod --overwrite --quiet
	$(foreach spec,$(STUDY_CAMPAIGNS),$(CAMPAIGN) --db $(DATABASE) run $(spec).json \
		$(ONLY_$(spec:_weighted_count=)) &&) true
	$(foreach table,table2 table3 table2_weighted_count table3_weighted_count,\
		$(CAMPAIGN) --db $(DATABASE) table $(table).json --csv $(RESULTS)/$(table).csv &&) true

figures: deps
	$(PYTHON) $(STUDY)/figures.py --db $(DATABASE) --out $(FIGURES)

# REPORT.md's one writer; "What sets the drag" comes from the scheme-space database and "How
# the numerical drag converges", with results/convergence.csv, from the convergence database,
# each when it exists.
report: deps
	$(PYTHON) $(STUDY)/report.py --db $(DATABASE) --figures $(FIGURES) \
		--out $(RESULTS)/REPORT.md --scheme-db $(SCHEME_SPACE_DATABASE) \
		--convergence-db $(CONVERGENCE_DATABASE) --convergence-csv results/convergence.csv
ifdef QUICK
	if [ -f results/remora.sqlite ]; then $(PYTHON) $(STUDY)/compare.py \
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
	$(PYTHON) $(STUDY)/speed_vs_error.py --db $(SPEED_DATABASE) \
		--out results/speed_vs_error.md --figures results/figures

# Individual against global time steps (issue 7): the Table 2 x1 cells, the Sedov blast and
# the Sod tube, one job at a time, into results/time_steps/; results/time_steps.md from it.
TIME_STEPS_DATABASE := results/time_steps/remora.sqlite
time-steps: build
	mkdir -p results/time_steps
	$(CAMPAIGN) --db $(TIME_STEPS_DATABASE) run time_steps.json --quiet
	$(CAMPAIGN) --db $(TIME_STEPS_DATABASE) run time_steps_sedov.json --quiet
	$(CAMPAIGN) --db $(TIME_STEPS_DATABASE) run time_steps_sod.json --quiet
	$(PYTHON) $(STUDY)/time_steps_report.py --db $(TIME_STEPS_DATABASE) \
		--out results/time_steps.md

# R_eff by estimator and the spread of realisations (issue 9): the Table 2 x1 cells over seeds
# (new glass and clump) and over clump positions in the same glass, into results/estimators/;
# results/estimators.md from it.
ESTIMATORS_DATABASE := results/estimators/remora.sqlite
estimators: build
	mkdir -p results/estimators
	$(CAMPAIGN) --db $(ESTIMATORS_DATABASE) run table2.json --only 'n_hot_factor=[1]' --quiet
	$(CAMPAIGN) --db $(ESTIMATORS_DATABASE) run clump_positions.json --quiet
	$(PYTHON) $(STUDY)/estimators_report.py --db $(ESTIMATORS_DATABASE) \
		--out results/estimators.md

# What sets the drag (issue 10): each scheme switch alone in the three x1 regimes at three clump
# positions, the two most influential crossed, and the paper's 18 cells for the paper's default
# and the combination closest to the paper, into results/scheme_space/; results/scheme_space.md
# and its tornado chart from it, then the report, which carries the same section, where the
# study's database is here.
scheme-space: build
	mkdir -p results/scheme_space
	$(CAMPAIGN) --db $(SCHEME_SPACE_DATABASE) run scheme_space.json --quiet
	$(CAMPAIGN) --db $(SCHEME_SPACE_DATABASE) run scheme_space_cross.json --quiet
	$(CAMPAIGN) --db $(SCHEME_SPACE_DATABASE) run scheme_space_tables.json --quiet
	$(PYTHON) $(STUDY)/scheme_space.py --db $(SCHEME_SPACE_DATABASE) \
		--out results/scheme_space.md --figures results/figures
	if [ -f $(DATABASE) ]; then $(MAKE) --no-print-directory report; fi

# The clump's temperature and size under each clump preparation, the first 0.6 Gyr of the
# Mach 1 cell (issue 10: why phase decoupling is also run with the floor).
clump-heating: build
	$(PYTHON) $(STUDY)/clump_heating.py --solver $(BUILD_DIR)/solver/solver \
		--out results/clump_heating.md

# How the numerical drag converges (issue 21): the convergence grid's cells that fit a
# workstation (its slurm_only ones are left to `campaign run convergence.json --backend
# slurm`) and the x1 cells' seeds, into results/convergence/; then the report, whose section
# and results/convergence.csv come from that database, where the study's database is here.
convergence: build
	mkdir -p results/convergence
	$(CAMPAIGN) --db $(CONVERGENCE_DATABASE) run convergence.json --quiet
	$(CAMPAIGN) --db $(CONVERGENCE_DATABASE) run convergence_scatter.json --quiet
	if [ -f $(DATABASE) ]; then $(MAKE) --no-print-directory report; fi
