# snowdrift: `make validate` sets up, builds and runs the paper's case; `make test` runs the tests.
# Both install what they need on a fresh Debian machine (libhdf5-dev via apt-get where missing).

SCENE  ?= pipelines/tsuchiya2002.toml
NAME   := $(basename $(notdir $(SCENE)))
OUT    ?= out/$(NAME)
BIN    := target/release
CARGO  ?= cargo
SUDO   := $(shell [ "$$(id -u)" -eq 0 ] || echo sudo)
APT    := DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get

.PHONY: all deps build test validate bench bench-dem clean help

all: build

help:
	@echo "make validate [SCENE=pipelines/quick.toml]  set up, build, run mesh -> ... for a scene"
	@echo "make test                                   set up, build, run the test suite (release)"
	@echo "make bench                                  throughput benchmarks (not part of the tests)"
	@echo "make bench-dem                              DEM throughput and settled packing vs LIGGGHTS (~15 min)"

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

# The validation chain, one file target per stage, so an interrupted run resumes where it stopped.
# Each stage resumes from its own restart files (--resume auto) when it was interrupted.
validate: build $(OUT)/profile/metrics.json
	@echo "validate: $(SCENE) -> $(OUT)"

$(OUT)/mesh.h5: $(SCENE) $(BIN)/snowdrift-mesh
	@mkdir -p $(OUT)
	$(BIN)/snowdrift-mesh --scene $(SCENE) -o $@

$(OUT)/bed.h5: $(OUT)/mesh.h5 $(BIN)/snowdrift-settle
	$(BIN)/snowdrift-settle --scene $(SCENE) --mesh $(OUT)/mesh.h5 -o $@ --resume auto

$(OUT)/run/flow0.h5: $(OUT)/mesh.h5 $(BIN)/snowdrift-couple
	$(BIN)/snowdrift-couple --scene $(SCENE) --mesh $(OUT)/mesh.h5 -o $(OUT)/run --flow-only

$(OUT)/run/done: $(OUT)/bed.h5 $(OUT)/run/flow0.h5
	$(BIN)/snowdrift-couple --scene $(SCENE) --mesh $(OUT)/mesh.h5 --bed $(OUT)/bed.h5 -o $(OUT)/run --resume auto
	@touch $@

$(OUT)/profile/metrics.json: $(OUT)/run/done $(BIN)/snowdrift-profile
	$(BIN)/snowdrift-profile --scene $(SCENE) --input $(OUT)/run -o $(OUT)/profile

bench: bench-dem

# DEM vs LIGGGHTS 3.8 (Debian `liggghts`, mpirun from mpi-default-bin) on the same beds, 2 threads
# against 2 processes; python3 with numpy for the peer driver. Last line: `ratio snowdrift/liggghts: X`.
bench-dem: deps
	@command -v liggghts >/dev/null 2>&1 || { echo "installing liggghts with apt-get"; \
	  $(APT) update -qq && $(APT) install -y -qq liggghts >/dev/null; }
	@python3 -c "import numpy" 2>/dev/null || python3 -m pip install -q numpy
	$(CARGO) bench --no-run --bench dem_peer
	python3 benches/bench_dem.py --work out/bench-dem

clean:
	rm -rf out

# snowdrift's steady no-snow air vs OpenFOAM v1912 simpleFoam realizableKE on the same mesh
# (issue 4); installs the Debian package openfoam if missing. About 20-30 min on 2 cores.
.PHONY: bench-cfd
bench-cfd:
	python3 benches/bench_cfd.py --workdir out/bench-cfd
