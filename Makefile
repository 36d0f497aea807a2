# kinlog -- `make demo` synthesizes, compiles and runs a solver for the default robot (Kinova Gen3 FPK);
# `make test` runs every test. Both install what is missing first (apt packages, .venv).
SHELL := /bin/bash
PY    := .venv/bin/python
APT_PACKAGES := gcc g++ clang make cmake pkg-config python3 python3-venv python3-dev libblas-dev liblapack-dev graphviz valgrind
ROBOTS  := gen3 ur5 panda kinova solo12 talos acrobot
QUERIES := fpk fvk fak rnea aba
# gen3 also has the hybrid-dynamics query with motion drivers (models/queries/achd.jsonld).
# closed chains: forward position kinematics with loop-closure checks, constrained forward dynamics.
# solo12 and talos also with a floating base (a free flyer from the world to the root link): <robot>-ff-<query>.
FF_ROBOTS := solo12 talos
# Analytical derivatives of the dynamics and M^-1 (any robot builds with python -m kinlog.targets).
# With a floating base: <robot>-ff-rnea-derivatives, <robot>-ff-aba-derivatives (Pinocchio's tangent convention).
DERIVATIVE_TARGETS := $(foreach r,$(ROBOTS),$(r)-rnea-derivatives $(r)-aba-derivatives $(r)-minv) \
                      $(foreach r,$(FF_ROBOTS),$(r)-ff-rnea-derivatives $(r)-ff-aba-derivatives)
# whole-body queries (joint-space inertia, frame Jacobians, centre of mass, nonlinear effects, gravity)
WHOLE_BODY := crba jacobian com nle gravity
# whole-body dynamics (centroidal momentum, Coriolis matrix, energies; impulses on each robot's contacts,
# kinlog/targets.py IMPULSE_CONTACTS), also with a floating base
DYNAMICS := centroidal coriolis energy
DYNAMICS_TARGETS := $(foreach r,gen3 ur5 panda kinova solo12 talos,$(foreach q,$(DYNAMICS) impulse,$(r)-$(q))) \
                    $(foreach r,$(FF_ROBOTS),$(foreach q,$(DYNAMICS) impulse,$(r)-ff-$(q)))
# frames' kinematic rates: dJ/dt and the frames' velocity and acceleration derivatives, on each robot's task
# frames (kinlog/targets.py TASK_FRAMES; gen3: link7), also with a floating base
FRAME_RATES := jacobian-dot frame-velocity-derivatives frame-acceleration-derivatives
FRAME_RATE_TARGETS := $(foreach r,gen3 ur5 panda kinova solo12 talos,$(foreach q,$(FRAME_RATES),$(r)-$(q))) \
                      $(foreach r,$(FF_ROBOTS),$(foreach q,$(FRAME_RATES),$(r)-ff-$(q)))
TARGETS := $(foreach r,$(ROBOTS),$(foreach q,$(QUERIES),$(r)-$(q))) gen3-achd \
           $(foreach r,$(FF_ROBOTS),$(foreach q,$(QUERIES),$(r)-ff-$(q))) \
           $(foreach r,gen3 ur5 panda,$(foreach q,$(WHOLE_BODY),$(r)-$(q))) \
           fourbar-fpk fourbar-fd fivebar-fpk fivebar-fd $(DERIVATIVE_TARGETS) $(DYNAMICS_TARGETS) \
           $(FRAME_RATE_TARGETS)

.PHONY: all demo test deps venv list check-targets clean bench tree-demo case-study case-study-proofs case-study-multirate case-study-dual-arm $(TARGETS) $(addsuffix -proofs,$(TARGETS))
all: demo

include dyn2b/dyn2b.mk

# System packages (as root on Debian); only what is missing is installed.
build/.deps:
	@missing=$$(for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing: $$missing"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	fi
	@mkdir -p build && touch $@
deps: build/.deps

# The local virtual environment: kinlog itself installed as users install it (pip, editable, with the
# test and import extras), its dependencies at the versions pinned in requirements.txt.
.venv/.stamp: requirements.txt pyproject.toml | build/.deps
	@test -x $(PY) || python3 -m venv .venv
	$(PY) -m pip install -q --disable-pip-version-check -r requirements.txt -e '.[test,mjcf,xacro,case-study]'
	@touch $@
venv: .venv/.stamp

demo: .venv/.stamp $(DYN2B_LIB)
	.venv/bin/kinlog synth models/kinova-gen3/*.jsonld --query models/queries/fpk.jsonld --robot gen3 --out build/gen3-fpk
	build/gen3-fpk/gen3_fpk_demo

# Tests keep their caches in build/ (KINLOG_CACHE), not in the user's cache. They run in one worker
# process per CPU (pytest-xdist), a test file per worker (--dist loadfile: a file's module fixtures are
# built once); the cache is safe to share (every entry is published whole). TEST_JOBS=0: no workers.
# Solvers are compiled at -O0 (KINLOG_OPT): the same numbers as -O2, bit for bit, in a sixth of gcc's
# time on a large scalar solver; tests/test_opt_levels.py compiles at -O2 and compares.
TEST_JOBS ?= auto
TEST_OPT ?= -O0
test: .venv/.stamp $(DYN2B_LIB) $(DYN2B_SO)
	KINLOG_CACHE=$(CURDIR)/build/test-cache KINLOG_OPT=$(TEST_OPT) $(PY) -m pytest -q -n $(TEST_JOBS) --dist loadfile tests

# make <robot>-<query>: build/<robot>-<query>/ with C sources, header, shared library, demo, IR, proofs.
$(TARGETS): .venv/.stamp $(DYN2B_LIB)
	$(PY) -m kinlog.targets $(firstword $(subst -, ,$@)) $(patsubst $(firstword $(subst -, ,$@))-%,%,$@) build/$@

# make <robot>-<query>-proofs: build the target, then verify its proof bundle independently.
$(addsuffix -proofs,$(TARGETS)): %-proofs: %
	$(PY) -m kinlog check-proofs build/$*/proofs --rules rules

# make case-study: the seed paper's case study: Gen3 + damping controller + logger on a simulated
# robot (ABA plant, 1 kHz), 10 s with a push down; build/case-study/log.csv and plot.png.
case-study: .venv/.stamp $(DYN2B_LIB)
	$(PY) -m case_study.run --out build/case-study

# make case-study-multirate: the same case study with the plant's articulated inertia at 100 Hz
# in the 1 kHz loop (articulated_inertia=cached) beside the full-rate run; build/case-study-multirate/:
# multirate.csv, multirate.png, multirate-summary.json (torque difference, time saved per period).
case-study-multirate: .venv/.stamp $(DYN2B_LIB)
	$(PY) -m case_study.multirate --out build/case-study-multirate

# make case-study-dual-arm: two Gen3 arms, instances of one model, on a parked mobile base carry a
# box (models/dual-arm/dual-arm.system.jsonld); the plant is the system's closed-chain forward dynamics, the
# controller its closed-chain inverse dynamics; 10 s at 1 kHz. build/case-study-dual-arm/: log.csv, plot.png,
# summary.json (tracking, squeeze and grasp errors, the per-period cost of each solver), and each solver's
# proof bundle, verified by the independent checker.
case-study-dual-arm: .venv/.stamp $(DYN2B_LIB)
	$(PY) -m case_study.dual_arm --out build/case-study-dual-arm
	@for s in plant id fpk jacobian fak; do \
	  $(PY) -m kinlog check-proofs build/case-study-dual-arm/$$s/proofs --rules rules || exit 1; \
	done

# make case-study-proofs: the case study's control solver's proof bundle, checked with the extension rules.
case-study-proofs: case-study
	$(PY) -m kinlog check-proofs build/case-study/control/proofs --rules rules --rules extensions/rules

# make tree-demo: a random TREE_N-joint tree (bench/gentree.py, seed 0; 2000 joints unless TREE_N says
# otherwise) through the path users take (validated), its RNEA solver compiled and its demo run: no
# generated line grows with the model, so any size compiles. TREE_ARGS go to kinlog synth.
TREE_N ?= 2000
tree-demo: .venv/.stamp $(DYN2B_LIB)
	@mkdir -p build/tree$(TREE_N)
	$(PY) bench/gentree.py $(TREE_N) build/tree$(TREE_N)/tree$(TREE_N).urdf
	.venv/bin/kinlog synth build/tree$(TREE_N)/tree$(TREE_N).urdf --query rnea --robot tree$(TREE_N) \
	  --out build/tree$(TREE_N)-rnea $(TREE_ARGS)
	build/tree$(TREE_N)-rnea/tree$(TREE_N)_rnea_demo | tail -n 3

list: .venv/.stamp
	@echo $(TARGETS) | tr ' ' '\n'

# make check-targets: build every target, verify each one's proof bundle, and run each demo program.
check-targets: $(addsuffix -proofs,$(TARGETS))
	@for t in $(TARGETS); do \
	  build/$$t/$$(echo $$t | tr - _)_demo >/dev/null || { echo "check-targets: $$t: demo failed" >&2; exit 1; }; \
	done
	@echo "check-targets: $(words $(TARGETS)) targets built, proofs verified, demos run"

# make bench: generated solvers vs Pinocchio (ns and instructions per call) and synthesis speed; a
# measurement, not a test (exits 0 when it ran). Table: build/bench/report.md. BENCH_ARGS=--quick for a short run.
bench: .venv/.stamp $(DYN2B_LIB)
	$(PY) bench/run.py $(BENCH_ARGS)
	$(PY) bench/linalg.py
	$(PY) bench/python_calls.py $(BENCH_ARGS)

clean:
	rm -rf build .kinlog-cache
	@echo "(the user cache, $${KINLOG_CACHE:-$${XDG_CACHE_HOME:-$$HOME/.cache}/kinlog}, is left as it is)"
