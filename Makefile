# snowdrift: `make validate` sets up, builds and runs the paper's case; `make test` runs the tests.
# Both install what they need on a fresh Debian machine (libhdf5-dev via apt-get where missing).

SCENE  ?= pipelines/tsuchiya2002.toml
NAME   := $(basename $(notdir $(SCENE)))
OUT    ?= out/$(NAME)
BIN    := target/release
CARGO  ?= cargo
SUDO   := $(shell [ "$$(id -u)" -eq 0 ] || echo sudo)
APT    := DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get
# Where the sweeps (calibrate, pareto) run: `local` (make -j here) or `slurm` (job arrays from
# this login node, pipelines/slurm/sweep.sh; see the README's cluster section).
SCHEDULER ?= local
ifeq ($(filter local slurm,$(SCHEDULER)),)
$(error SCHEDULER = $(SCHEDULER): allowed values are local and slurm)
endif

.PHONY: FORCE pyenv estimate all deps build test validate paper paper-report bench bench-dem scaling stability calibrate pareto cohesion-study cohesion-report clean help \
  slurm-deps slurm-test calibrate-slurm pareto-slurm

all: build

help:
	@echo "make validate [SCENE=pipelines/quick.toml]  set up, build, run mesh -> ... for a scene"
	@echo "make test                                   set up, build, run the test suite (release)"
	@echo "make bench                                  throughput benchmarks (not part of the tests)"
	@echo "make bench-dem                              DEM throughput on three beds vs LIGGGHTS (~25 min)"
	@echo "make bench-case1                            full-resolution Case 1 per simulated second, before issue 27 vs main (~15 min)"
	@echo "make scaling                                cost per particle-step and per cell-step, 10^4 - 10^6 (~10 min)"
	@echo "make stability                              DEM stability map: dt/T_R 0.05-2, cohesion on/off (~3 min)"
	@echo "make bench-cfd                              steady air vs OpenFOAM simpleFoam on the same mesh (~25 min)"
	@echo "make air-vs-openfoam SCENE=...              a block building's air vs OpenFOAM over every roof (~5-10 min)"
	@echo "make calibrate                              the Eq. (34) sweep of short coupled runs on the quick scene (~40 min)"
	@echo "make pareto [PARETO_JOBS=2]                 speed-accuracy sweep on the quick roof -> validation/pareto (~40 min)"
	@echo "make slurm-test                             the cluster path on a private one-node Slurm (~8 min)"
	@echo "make calibrate|pareto SCHEDULER=slurm       a sweep as Slurm job arrays (README: clusters)"
	@echo "make cohesion-study                         coarse-grained Case 1 under each cohesion reading -> validation/cohesion (~4-5 h)"
	@echo "make paper [SCALE=cg2]                      the paper's Table 3 Cases 1-4 and Table 4, one validate chain each (cg2: ~12 h)"

# System packages: libhdf5 for the checkpoints, h5dump for inspecting them. Installed only if absent.
deps:
	@if ! command -v pkg-config >/dev/null 2>&1 || ! pkg-config --exists hdf5 || ! command -v h5dump >/dev/null 2>&1; then \
	  echo "installing libhdf5-dev, hdf5-tools, pkg-config with apt-get"; \
	  $(APT) update -qq && $(APT) install -y -qq libhdf5-dev hdf5-tools pkg-config >/dev/null; \
	fi

build: deps
	$(CARGO) build --release

test: build
	$(CARGO) test --release

# The cluster path (pipelines/slurm/) tested against a private one-node Slurm started under
# out/slurm-test/ (tests/slurm/run.sh): the chain with a requeued coupled run, the calibration
# sweep as job arrays against the local sweep, a cancelled sweep resubmitted, refusals.
slurm-deps:
	@if ! command -v slurmctld >/dev/null 2>&1 || ! command -v slurmd >/dev/null 2>&1 || \
	    ! command -v sbatch >/dev/null 2>&1 || ! command -v munged >/dev/null 2>&1; then \
	  echo "installing slurmctld, slurmd, slurm-client, munge with apt-get"; \
	  $(APT) update -qq && $(APT) install -y -qq --no-install-recommends slurmctld slurmd slurm-client munge >/dev/null; \
	fi

slurm-test: build slurm-deps
	tests/slurm/run.sh

# The validation chain, one file target per stage, so an interrupted run resumes where it stopped.
# Each stage resumes from its own restart files (--resume auto) when it was interrupted.
# A stage depends on the keys it reads, not on the whole scene: $(OUT)/keys/<scope> holds their
# hash (snowdrift-validate keys, rewritten only when it changes), so a new wind speed re-runs the
# air and the coupled run but keeps the mesh and the bed, and a new bin width only the profile.
# The coupled run goes to the scene's end time, then on in steps until the depth profile is stable
# by the criteria file (pipelines/<scene>.criteria.toml), at most to the criteria's cap; the report
# judges the criteria and fails the target (exit 1) if a required one fails.
CRITERIA ?= $(SCENE:.toml=.criteria.toml)
# The paper's case reports into validation/, its coarse-grained run into validation/case1-cg2/.
REPORT   ?= $(if $(filter pipelines/tsuchiya2002.toml,$(SCENE)),validation,$(if $(filter pipelines/tsuchiya2002-cg2.toml,$(SCENE)),validation/case1-cg2,$(OUT)/validation))

# The paper's cases (Table 3 Cases 1-4, Table 4; issue 26): one validate chain each, cheapest
# first, so an interrupted set resumes where it stopped. SCALE=cg2 runs the coarse-grained twins.
# A case with a record (validation/paper[-cg2]/cases/, its scene unchanged) and no chain folder
# is not run again: the report reads it from the record.
# A case that fails does not stop the set: out/paper/status[-cg2].tsv lists each case's make
# exit (0 every criterion passed; 2 a criterion or a stage failed: its report and the log say
# which) and its report.
SCALE ?= full
ifeq ($(filter full cg2,$(SCALE)),)
$(error SCALE = $(SCALE): allowed values are full and cg2)
endif
PAPER_CASES  := tsuchiya2002 zhao2016-case2 zhao2016-table4-h050 zhao2016-table4-h075 zhao2016-case3 zhao2016-case4
PAPER_SUFFIX := $(if $(filter cg2,$(SCALE)),-cg2,)
# Case 1 again with another particle seed: the two realisations' difference is the report's
# yardstick for "the same form", once the second has run (or its record is kept).
PAPER_SCATTER := tsuchiya2002-seed2$(PAPER_SUFFIX)
PAPER_SCATTER_ARG := $(if $(wildcard out/$(PAPER_SCATTER)/run/done validation/paper$(PAPER_SUFFIX)/cases/$(PAPER_SCATTER).json),--scatter-case pipelines/$(PAPER_SCATTER).toml=out/$(PAPER_SCATTER))
# Earlier runs of the cases (records kept when a case was run again): more realisation pairs.
PAPER_REALISATIONS := validation/paper$(PAPER_SUFFIX)/realisations
PAPER_SCATTER_ARG += $(if $(wildcard $(PAPER_REALISATIONS)/*.json),--realisations $(PAPER_REALISATIONS))
PAPER_STATUS := out/paper/status$(PAPER_SUFFIX).tsv
# The Eq. (34) fits of the roof sweep (validation/calibration-roof, coarse-grained parcels, so
# for the cg2 set only): the report judges the paper's compensated speeds of Cases 2 and 4.
PAPER_COMPENSATION := $(if $(PAPER_SUFFIX),$(foreach f,validation/calibration-roof/calibration.toml validation/calibration-roof/mode2/calibration.toml,--compensation $(f)))
paper: build
	@mkdir -p out/paper; [ -s $(PAPER_STATUS) ] || printf 'case\texit\treport\n' > $(PAPER_STATUS)
	@# Each case's line replaces its earlier one; the cases not run now keep theirs.
	@for c in $(PAPER_CASES) tsuchiya2002-seed2; do \
	  n=$$c$(PAPER_SUFFIX); \
	  if [ $$c = tsuchiya2002 ]; then r=$(if $(PAPER_SUFFIX),validation/case1-cg2,validation); else r=validation/paper/$$n; fi; \
	  if [ ! -d out/$$n ] && $(BIN)/snowdrift-validate recorded --scene pipelines/$$n.toml -o validation/paper$(PAPER_SUFFIX) >/dev/null 2>&1; then \
	    echo "$$n: recorded in validation/paper$(PAPER_SUFFIX)/cases/, not run again (delete its record to run it)"; continue; fi; \
	  $(MAKE) --no-print-directory -o build validate SCENE=pipelines/$$n.toml REPORT=$$r; rc=$$?; \
	  grep -v "^$$n	" $(PAPER_STATUS) > $(PAPER_STATUS).new; \
	  printf '%s\t%s\t%s\n' $$n $$rc $$r >> $(PAPER_STATUS).new; mv $(PAPER_STATUS).new $(PAPER_STATUS); \
	done; cat $(PAPER_STATUS)
	$(MAKE) --no-print-directory -o build paper-report SCALE=$(SCALE)

# Fig. 11 and 12, the table per case and the verdicts (lib/validation/paper.rs) from whatever
# cases have finished; the others are listed as not yet run. Each case read from its chain
# leaves its record in validation/paper[-cg2]/cases/ (commit it): a case whose chain folder is
# gone (a new machine) is read from its record while its scene is unchanged.
paper-report: build
	$(BIN)/snowdrift-validate paper $(foreach c,$(PAPER_CASES),--case pipelines/$(c)$(PAPER_SUFFIX).toml=out/$(c)$(PAPER_SUFFIX)) $(PAPER_SCATTER_ARG) $(PAPER_COMPENSATION) \
	  --title "The paper's cases$(if $(PAPER_SUFFIX), in coarse grains (l = 2))" -o validation/paper$(PAPER_SUFFIX)

# The report is re-judged on every `make validate` (cheap), so a failed criterion keeps failing.
validate: build estimate $(OUT)/profile/metrics.json $(OUT)/air/air-models.md
	$(BIN)/snowdrift-validate report --scene $(SCENE) --criteria $(CRITERIA) --run $(OUT)/run \
	  --profile $(OUT)/profile --append $(OUT)/air/air-models.md -o $(REPORT)

# Said before any work: each stage's work and its time from data/cost-model.toml.
estimate: build
	@$(BIN)/snowdrift-validate estimate --scene $(SCENE) --criteria $(CRITERIA)

# The no-snow air for each turbulence option, against the wind tunnel's -0.4 and, on the Case 1
# mesh, against the committed OpenFOAM results of each model (realizableKE, kEpsilon, kOmegaSST).
$(OUT)/air/air-models.md: $(OUT)/mesh.h5 $(OUT)/keys/flow $(BIN)/snowdrift-air
	$(BIN)/snowdrift-air --scene $(SCENE) --mesh $(OUT)/mesh.h5 -o $(OUT)/air

$(OUT)/keys/%: FORCE | $(BIN)/snowdrift-validate
	@$(BIN)/snowdrift-validate keys --scene $(SCENE) --scope $* -o $@
FORCE:

$(OUT)/mesh.h5: $(OUT)/keys/mesh $(BIN)/snowdrift-mesh
	@mkdir -p $(OUT)
	$(BIN)/snowdrift-mesh --scene $(SCENE) -o $@

$(OUT)/bed.h5: $(OUT)/mesh.h5 $(OUT)/keys/bed $(BIN)/snowdrift-settle
	$(BIN)/snowdrift-settle --scene $(SCENE) --mesh $(OUT)/mesh.h5 -o $@ --resume auto

$(OUT)/run/flow0.h5: $(OUT)/mesh.h5 $(OUT)/keys/flow $(BIN)/snowdrift-couple
	$(BIN)/snowdrift-couple --scene $(SCENE) --mesh $(OUT)/mesh.h5 -o $(OUT)/run --flow-only

# A profile older than the run's keys is of a run made with other keys: it must not say "stable".
$(OUT)/run/done: $(OUT)/bed.h5 $(OUT)/run/flow0.h5 $(OUT)/keys/run $(CRITERIA) $(BIN)/snowdrift-profile $(BIN)/snowdrift-validate
	@if [ -f $(OUT)/profile/metrics.json ] && [ $(OUT)/keys/run -nt $(OUT)/profile/metrics.json ]; then rm -rf $(OUT)/profile; fi
	@while :; do \
	  t=$$($(BIN)/snowdrift-validate next --scene $(SCENE) --criteria $(CRITERIA) --profile $(OUT)/profile) || exit $$?; \
	  [ "$$t" = done ] && break; \
	  echo "couple: on to t = $$t s"; \
	  $(BIN)/snowdrift-couple --scene $(SCENE) --mesh $(OUT)/mesh.h5 --bed $(OUT)/bed.h5 -o $(OUT)/run --resume auto --until $$t || exit $$?; \
	  $(BIN)/snowdrift-profile --scene $(SCENE) --criteria $(CRITERIA) --input $(OUT)/run -o $(OUT)/profile --quiet || exit $$?; \
	done
	@touch $@

$(OUT)/profile/metrics.json: $(OUT)/run/done $(OUT)/keys/profile $(BIN)/snowdrift-profile $(CRITERIA)
	$(BIN)/snowdrift-profile --scene $(SCENE) --criteria $(CRITERIA) --input $(OUT)/run -o $(OUT)/profile

# The Eq. (34) sweep (Sect. 3.5.2): short coupled runs of the quick scene on the grid of
# pipelines/calibrate/quick.toml, then the fit and the compensated speed -> $(CAL_OUT)/calibration.*
# `snowdrift-calibrate sweep` writes one scene per point (unchanged files untouched) and
# points.mk; the sub-make then builds one file target per stage and point, so an interrupted
# sweep resumes where it stopped (each run also resumes from its own checkpoints). Binaries are
# order-only prerequisites: relinking does not restart a finished sweep (rm -rf $(CAL_OUT) does).
CAL_PLAN ?= pipelines/calibrate/quick.toml
CAL_OUT  ?= out/calibrate
# A folder in git for the runs' records (snowdrift-calibrate record): each finished point
# leaves one, and a sweep resumed on a new machine runs only the points without. Empty: none.
CAL_RECORDS ?=

calibrate: build
	$(BIN)/snowdrift-calibrate sweep --plan $(CAL_PLAN) -o $(CAL_OUT)
	$(MAKE) --no-print-directory CAL_SWEEP=1 $(if $(filter slurm,$(SCHEDULER)),calibrate-slurm,$(CAL_OUT)/calibration.toml)

ifdef CAL_SWEEP
include $(CAL_OUT)/points.mk
.PRECIOUS: $(CAL_OUT)/%/mesh.h5 $(CAL_OUT)/m2-%/bed.h5 $(CAL_OUT)/m3-%/bed.h5 $(CAL_OUT)/%/run/flow0.h5 \
  $(CAL_OUT)/%/run/done

$(CAL_OUT)/%/mesh.h5: $(CAL_OUT)/%/scene.toml | $(BIN)/snowdrift-mesh
	$(BIN)/snowdrift-mesh --scene $< -o $@

# Mode 2 starts from the settled base bed, relabelled per point (the settle stage reads none of
# the keys a point changes); mode 3 has no bed, its settle stage writes an empty one.
$(CAL_OUT)/base/bed.h5: $(CAL_OUT)/base/mesh.h5 | $(BIN)/snowdrift-settle
	$(BIN)/snowdrift-settle --scene $(CAL_OUT)/base/scene.toml --mesh $< -o $@ --resume auto
$(CAL_OUT)/m2-%/bed.h5: $(CAL_OUT)/m2-%/scene.toml $(CAL_OUT)/base/bed.h5 | $(BIN)/snowdrift-calibrate
	$(BIN)/snowdrift-calibrate rebase --from $(CAL_OUT)/base/bed.h5 --scene $< -o $@
$(CAL_OUT)/m3-%/bed.h5: $(CAL_OUT)/m3-%/mesh.h5 | $(BIN)/snowdrift-settle
	$(BIN)/snowdrift-settle --scene $(CAL_OUT)/m3-$*/scene.toml --mesh $< -o $@ --quiet

# The no-snow air of the point's inlet speed (about 10 s), then the coupled run. A run that stops
# on a numerical error (exit 3) leaves its message in run/failed and the sweep goes on: the fit
# lists it and leaves it out (rm its run/done and run/failed to try it again).
$(CAL_OUT)/%/run/flow0.h5: $(CAL_OUT)/%/mesh.h5 | $(BIN)/snowdrift-couple
	$(BIN)/snowdrift-couple --scene $(CAL_OUT)/$*/scene.toml --mesh $< -o $(CAL_OUT)/$*/run --flow-only
$(CAL_OUT)/%/run/done: $(CAL_OUT)/%/bed.h5 $(CAL_OUT)/%/run/flow0.h5
	@rm -f $(CAL_OUT)/$*/run/failed
	$(BIN)/snowdrift-couple --scene $(CAL_OUT)/$*/scene.toml --mesh $(CAL_OUT)/$*/mesh.h5 \
	  --bed $< -o $(CAL_OUT)/$*/run --resume auto 2>$(CAL_OUT)/$*/run/stderr.txt; rc=$$?; \
	  cat $(CAL_OUT)/$*/run/stderr.txt >&2; \
	  if [ $$rc -eq 3 ]; then mv $(CAL_OUT)/$*/run/stderr.txt $(CAL_OUT)/$*/run/failed; \
	  elif [ $$rc -ne 0 ]; then exit $$rc; \
	  $(if $(CAL_RECORDS),else $(BIN)/snowdrift-calibrate record --scene $(CAL_BASE) --run $(CAL_OUT)/$*/run $(CAL_WINDOW_FLAG) -o $(CAL_RECORDS);) fi
	@touch $@

# With CAL_RECORDS, the points that have a record there are not run again, and the fit reads
# them from it.
CAL_TODO = $(if $(CAL_RECORDS),$(foreach p,$(CAL_POINTS),$(if $(wildcard $(CAL_RECORDS)/$(p).json),,$(p))),$(CAL_POINTS))
$(CAL_OUT)/calibration.toml: $(CAL_TODO:%=$(CAL_OUT)/%/run/done) | $(BIN)/snowdrift-calibrate
	$(BIN)/snowdrift-calibrate --scene $(CAL_BASE) --runs $(CAL_POINTS:%=$(CAL_OUT)/%/run) \
	  --target-rate $(CAL_TARGET_RATE) $(CAL_FIT_FLAGS) $(if $(CAL_RECORDS),--records $(CAL_RECORDS)) -o $(CAL_OUT)

# The same files as job arrays, one per stage; the mode-2 points share the base bed (prelude).
calibrate-slurm:
	pipelines/slurm/sweep.sh --name calibrate --logs $(CAL_OUT)/slurm \
	  --make "CAL_SWEEP=1 CAL_PLAN=$(CAL_PLAN) CAL_OUT=$(CAL_OUT)" --points "$(CAL_POINTS)" \
	  --scene '$(CAL_OUT)/{point}/scene.toml' $(if $(CAL_POINTS_M2),--prelude $(CAL_OUT)/base/bed.h5) \
	  --stage mesh='$(CAL_OUT)/{point}/mesh.h5' --stage bed='$(CAL_OUT)/{point}/bed.h5' \
	  --stage air='$(CAL_OUT)/{point}/run/flow0.h5' --stage couple='$(CAL_OUT)/{point}/run/done' \
	  --final $(CAL_OUT)/calibration.toml
endif

# The speed-accuracy sweep (issue 8): pipelines/pareto/quick.toml names a base scene and one-knob
# points; `snowdrift-pareto sweep` writes one scene per point (unchanged files untouched) and
# points.mk; the sub-make builds one file target per stage and point, so an interrupted sweep
# resumes where it stopped (settle and couple also resume from their own checkpoints). Every
# stage runs under `snowdrift-pareto time`, which appends its wall and CPU time to the point's
# timing.tsv. Points equal to the base in every table the settle stage reads take the base's
# bed relabelled (their cost counts the base's settle). rm -rf $(PARETO_OUT) starts afresh.
PARETO_PLAN ?= pipelines/pareto/quick.toml
PARETO_OUT  ?= out/pareto
PARETO_JOBS ?= 2
PARETO_REPORT ?= validation/pareto

pareto: build
	$(BIN)/snowdrift-pareto sweep --plan $(PARETO_PLAN) -o $(PARETO_OUT)
	$(MAKE) --no-print-directory -k -j$(PARETO_JOBS) PARETO_SWEEP=1 $(if $(filter slurm,$(SCHEDULER)),pareto-slurm,$(PARETO_REPORT)/pareto.csv)

ifdef PARETO_SWEEP
include $(PARETO_OUT)/points.mk
PT = $(BIN)/snowdrift-pareto time --log $(PARETO_OUT)/$*/timing.tsv --stage
.PRECIOUS: $(PARETO_OUT)/%/mesh.h5 $(PARETO_OUT)/%/bed.h5 $(PARETO_OUT)/%/run/flow0.h5 \
  $(PARETO_OUT)/%/run/done $(PARETO_OUT)/%/profile/metrics.json

$(PARETO_OUT)/%/mesh.h5: $(PARETO_OUT)/%/scene.toml | $(BIN)/snowdrift-mesh
	$(PT) mesh -- $(BIN)/snowdrift-mesh --scene $< -o $@

$(PARETO_OWN_BED:%=$(PARETO_OUT)/%/bed.h5): $(PARETO_OUT)/%/bed.h5: $(PARETO_OUT)/%/mesh.h5 | $(BIN)/snowdrift-settle
	$(PT) settle -- $(BIN)/snowdrift-settle --scene $(PARETO_OUT)/$*/scene.toml --mesh $< -o $@ --resume auto --quiet
$(PARETO_SHARED_BED:%=$(PARETO_OUT)/%/bed.h5): $(PARETO_OUT)/%/bed.h5: $(PARETO_OUT)/%/scene.toml $(PARETO_OUT)/base/bed.h5 | $(BIN)/snowdrift-calibrate
	$(PT) rebase -- $(BIN)/snowdrift-calibrate rebase --from $(PARETO_OUT)/base/bed.h5 --scene $< -o $@

$(PARETO_OUT)/%/run/flow0.h5: $(PARETO_OUT)/%/mesh.h5 | $(BIN)/snowdrift-couple
	$(PT) flow0 -- $(BIN)/snowdrift-couple --scene $(PARETO_OUT)/$*/scene.toml --mesh $< -o $(PARETO_OUT)/$*/run --flow-only --quiet

# A run that stops on a numerical error (exit 3) leaves its message in run/failed: the report
# lists the point as failed and the sweep goes on (rm run/done run/failed to try it again).
$(PARETO_OUT)/%/run/done: $(PARETO_OUT)/%/bed.h5 $(PARETO_OUT)/%/run/flow0.h5
	@rm -f $(PARETO_OUT)/$*/run/failed
	$(PT) couple -- $(BIN)/snowdrift-couple --scene $(PARETO_OUT)/$*/scene.toml --mesh $(PARETO_OUT)/$*/mesh.h5 \
	  --bed $< -o $(PARETO_OUT)/$*/run --resume auto --quiet 2>$(PARETO_OUT)/$*/run/stderr.txt; rc=$$?; \
	  cat $(PARETO_OUT)/$*/run/stderr.txt >&2; \
	  if [ $$rc -eq 3 ]; then mv $(PARETO_OUT)/$*/run/stderr.txt $(PARETO_OUT)/$*/run/failed; \
	  elif [ $$rc -ne 0 ]; then exit $$rc; fi
	@touch $@

# The depth profile of the last snapshot (not part of a point's cost); a failed run has none.
$(PARETO_OUT)/%/profile/metrics.json: $(PARETO_OUT)/%/run/done | $(BIN)/snowdrift-profile
	@if [ -f $(PARETO_OUT)/$*/run/failed ]; then mkdir -p $(@D); echo '{}' > $@; else \
	  $(PT) profile -- $(BIN)/snowdrift-profile --scene $(PARETO_OUT)/$*/scene.toml --input $(PARETO_OUT)/$*/run \
	  -o $(PARETO_OUT)/$*/profile --quiet; fi

$(PARETO_REPORT)/pareto.csv: $(PARETO_POINTS:%=$(PARETO_OUT)/%/profile/metrics.json) $(PARETO_PLAN) | $(BIN)/snowdrift-pareto
	$(BIN)/snowdrift-pareto report --plan $(PARETO_PLAN) --sweep $(PARETO_OUT) \
	  $(if $(wildcard $(PARETO_PLAN:.toml=.notes.md)),--notes $(PARETO_PLAN:.toml=.notes.md)) -o $(PARETO_REPORT)

# The same files as job arrays, one per stage; points that share the base's bed wait for it.
pareto-slurm:
	pipelines/slurm/sweep.sh --name pareto --logs $(PARETO_OUT)/slurm \
	  --make "PARETO_SWEEP=1 PARETO_PLAN=$(PARETO_PLAN) PARETO_OUT=$(PARETO_OUT) PARETO_REPORT=$(PARETO_REPORT)" \
	  --points "$(PARETO_POINTS)" --scene '$(PARETO_OUT)/{point}/scene.toml' \
	  $(if $(strip $(PARETO_SHARED_BED)),--prelude $(PARETO_OUT)/base/bed.h5) \
	  --stage mesh='$(PARETO_OUT)/{point}/mesh.h5' --stage bed='$(PARETO_OUT)/{point}/bed.h5' \
	  --stage air='$(PARETO_OUT)/{point}/run/flow0.h5' --stage couple='$(PARETO_OUT)/{point}/run/done' \
	  --stage profile='$(PARETO_OUT)/{point}/profile/metrics.json' --final $(PARETO_REPORT)/pareto.csv
endif

# The cohesion sensitivity study (issue 25), also the accuracy check of the implicit dashpots
# (issue 27): the coarse-grained Case 1 to 3.0 s under each reading of the friction cap and the
# cohesive area, beside two bed seeds at the explicit dashpots' step, as points of the pareto
# sweep's resumable chains (one at a time: each takes both cores), each followed by the
# comparison -> validation/cohesion/, which keeps the finished point's record in points/<id>/
# (committed; a recorded point is not run again). About 5-6 h on this 2-core machine (each
# explicit point about 70 min, each implicit one 45 min); interrupted, the same command resumes
# every point where it stopped, and `make cohesion-report` compares whatever has finished or is
# running so far.
COHESION_PLAN ?= pipelines/cohesion/case1-cg2.toml
COHESION_OUT  ?= out/cohesion
COHESION_REPORT ?= validation/cohesion

cohesion-study: build
	$(BIN)/snowdrift-pareto sweep --plan $(COHESION_PLAN) -o $(COHESION_OUT)
	@for p in $$(sed -n 's/^PARETO_POINTS := //p' $(COHESION_OUT)/points.mk); do \
	  if [ -f $(COHESION_REPORT)/points/$$p/figures.json ]; then echo "$$p: recorded, not run again"; continue; fi; \
	  $(MAKE) --no-print-directory PARETO_SWEEP=1 PARETO_PLAN=$(COHESION_PLAN) PARETO_OUT=$(COHESION_OUT) \
	    $(COHESION_OUT)/$$p/profile/metrics.json; \
	  $(MAKE) --no-print-directory cohesion-report || exit $$?; \
	done

# Points still running are profiled as far as their snapshots go (profile-partial/).
cohesion-report: build
	@for d in $(COHESION_OUT)/*/; do \
	  if [ ! -f $$d/run/done ] && ls $$d/run/snap-*.h5 >/dev/null 2>&1; then \
	    $(BIN)/snowdrift-profile --scene $$d/scene.toml --input $$d/run -o $$d/profile-partial --quiet || exit $$?; \
	  fi; done
	$(BIN)/snowdrift-pareto compare --plan $(COHESION_PLAN) --sweep $(COHESION_OUT) \
	  --title "Cohesion readings on the coarse-grained Case 1" -o $(COHESION_REPORT)

bench: bench-dem

# One Python environment for every target that runs a script (the benchmarks' peer drivers):
# a virtual environment under out/ with benches/requirements.txt, made once, remade when the
# requirements change. tests/python_setup.rs makes one in a clean folder and imports every script.
PYENV ?= out/pyenv
PY    := $(PYENV)/bin/python
pyenv: $(PYENV)/.ready
$(PYENV)/.ready: benches/requirements.txt
	python3 -m venv $(PYENV)
	$(PYENV)/bin/python -m pip install -q --disable-pip-version-check -r benches/requirements.txt
	@touch $@

# DEM vs LIGGGHTS 3.8 (Debian `liggghts`, mpirun from mpi-default-bin) on the same beds, 2 threads
# against 2 processes; the peer driver runs in the shared Python environment (make pyenv). Last line: `ratio snowdrift/liggghts: X`.
bench-dem: deps $(PYENV)/.ready
	@command -v liggghts >/dev/null 2>&1 || { echo "installing liggghts with apt-get"; \
	  $(APT) update -qq && $(APT) install -y -qq liggghts >/dev/null; }
	$(CARGO) bench --no-run --bench dem_peer
	$(PY) benches/bench_dem.py --work out/bench-dem

# The full-resolution Case 1's wall time per simulated second (issue 27): the build at
# BENCH_BEFORE (the commit before issue 27's implicit dashpots, in a git worktree under out/)
# against main, alternating, 0.01 s of coupled time each from one checkpoint of the Case 1 chain
# with the drift forming (made here first when the chain has none: the settle and the first
# 0.52 s, about 1 h on 2 idle cores). Last line: `ratio before/after wall per simulated second: X`.
BENCH_BEFORE ?= 2634f8c
BENCH_TREE   := out/bench-case1/before
# Five alternating runs of each build: on a shared machine single runs of the same build vary by
# up to a quarter, and the median of three moved the ratio by 0.1.
BENCH_REPEATS ?= 5
.PHONY: bench-case1
bench-case1: build $(PYENV)/.ready
	@[ -d $(BENCH_TREE) ] || git worktree add --detach $(BENCH_TREE) $(BENCH_BEFORE)
	cd $(BENCH_TREE) && $(CARGO) build --release --bin snowdrift-couple --bin snowdrift-mesh
	@# Only when missing: a bed or air of an older build serves the bench as well (no re-settle).
	@[ -f out/tsuchiya2002/bed.h5 ] && [ -f out/tsuchiya2002/run/flow0.h5 ] || \
	  $(MAKE) --no-print-directory -o build out/tsuchiya2002/bed.h5 out/tsuchiya2002/run/flow0.h5 SCENE=pipelines/tsuchiya2002.toml
	$(PY) benches/bench_case1.py --before-bin $(BENCH_TREE)/target/release \
	  --before-scene $(BENCH_TREE)/pipelines/tsuchiya2002.toml --before-rev $(BENCH_BEFORE) \
	  --repeats $(BENCH_REPEATS) --record benches/bench_case1_last_run.txt

# Cost per particle-step (10^4 - 10^6 grains) and per cell-step (10^4 - 10^6 cells), each point in
# its own process for its peak memory; log-log chart with the fitted exponents (issue 8).
scaling: deps
	$(CARGO) bench --bench scaling -- all validation/scaling

# The stability map (issue 8): DEM dt/T_R with and without cohesion, CFD CFL, alpha_min, the
# coupling interval, dilute against dense drag; each point stable, detected (named), wrong without
# a detector, or a physical failure. About 13 min on a loaded machine.
stability: deps
	$(CARGO) bench --bench stability -- validation/stability

clean:
	rm -rf out

# snowdrift's steady no-snow air vs OpenFOAM v1912 simpleFoam realizableKE on the same mesh
# (issue 4); installs the Debian package openfoam if missing. About 20-30 min on 2 cores.
.PHONY: bench-cfd
bench-cfd: deps $(PYENV)/.ready
	$(PY) benches/bench_cfd.py --workdir out/bench-cfd

# Any block building's no-snow air against OpenFOAM simpleFoam (realizableKE, 4000 iterations)
# on the same mesh: u/U0 and the reversed-flow zones on lines 0.05/0.1/0.2 H above every roof
# (issue 23) -> validation/blocks/<scene>/air-vs-openfoam.md. About 5 min per 10,000 cells.
AIR_DIR = out/blocks-air/$(NAME)
.PHONY: air-vs-openfoam
air-vs-openfoam: deps build $(PYENV)/.ready
	@which simpleFoam > /dev/null || apt-get install -y openfoam
	@mkdir -p $(AIR_DIR) validation/blocks/$(NAME)
	$(BIN)/snowdrift-mesh --scene $(SCENE) -o $(AIR_DIR)/mesh.h5 --quiet
	$(BIN)/snowdrift-couple --scene $(SCENE) --mesh $(AIR_DIR)/mesh.h5 -o $(AIR_DIR)/ours --flow-only --quiet
	@# The scene's inlet (Table 2's defaults where it sets none) for OpenFOAM's inlet and U0.
	@v=$$(sed -n 's/^reference_speed_m_s *= *//p' $(SCENE)); z=$$(sed -n 's/^reference_height_m *= *//p' $(SCENE)); \
	  a=$$(sed -n 's/^power_law_exponent *= *//p' $(SCENE)); \
	  printf '{"v_b":%s,"z_b":%s,"alpha":%s,"rho":1.225,"mu":1.79e-5,"turbulence":"realizableKE","iterations":4000}\n' \
	  $${v:-24.0} $${z:-10.0} $${a:-0.16} > $(AIR_DIR)/params.json
	$(PY) benches/peers/openfoam/run.py --mesh $(AIR_DIR)/mesh.h5 --params $(AIR_DIR)/params.json --workdir $(AIR_DIR) > $(AIR_DIR)/of.json
	cp $(AIR_DIR)/of.json validation/blocks/$(NAME)/openfoam.json
	$(PY) benches/peers/openfoam/roof_lines.py --ours $(AIR_DIR)/ours/flow0.h5 --openfoam $(AIR_DIR) \
	  --params $(AIR_DIR)/params.json --title "$(SCENE)" \
	  --out validation/blocks/$(NAME)/air-vs-openfoam.md --csv validation/blocks/$(NAME)/air-vs-openfoam.csv
