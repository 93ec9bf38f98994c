# torq: top-level entry points. Every target installs what it needs first.
BUILD_DIR ?= build
JOBS ?= 2
# Extra CMake options, e.g. CMAKE_FLAGS=-DTORQ_WERROR=ON (as CI does).
CMAKE_FLAGS ?=
APT_PACKAGES := cmake g++ make pkg-config libeigen3-dev liburdfdom-dev libtinyxml2-dev \
  nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev libmujoco-dev \
  libqhull-dev coinor-libipopt-dev libyaml-cpp-dev \
  libopenblas0-serial chromium fonts-dejavu-core \
  pybind11-dev python3-dev python3-numpy python3-pytest python3-yaml python3-venv \
  slurm-wlm munge
# Node.js and npm build the viewer's page (viewer/, npm ci at build time). Installed from
# Debian only when no node and npm are on the PATH: a Node.js from elsewhere that bundles
# npm conflicts with Debian's npm package.
NODE_PACKAGES := nodejs npm

.PHONY: deps build test sanitize fuzz fuzz-campaign demo bench experiments models clean

# Installs the Debian packages the build, tests, demo and benchmarks need. Quiet and
# quick when everything is already there.
deps:
	@missing=$$(for p in $(APT_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; done; \
	  command -v node >/dev/null && command -v npm >/dev/null || echo $(NODE_PACKAGES)); \
	if [ -n "$$missing" ]; then \
	  echo "installing:" $$missing; \
	  SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing >/dev/null; \
	fi

$(BUILD_DIR)/CMakeCache.txt:
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j$(JOBS)

test: deps
	$(MAKE) build
	cd $(BUILD_DIR) && ctest --output-on-failure -j$(JOBS)

# The tests again with AddressSanitizer and UndefinedBehaviorSanitizer (TORQ_SANITIZE), in a
# build folder of their own: the spatial algebra, the models, the dynamics algorithms and
# their derivatives, the readers' mutation tests and the KKT solver's tests (README,
# "Checks"). The transcription's and the other solvers' tests can join them (append their
# layers here) once CI's time allows; the
# command line, the simulator and the viewer, with the full solves of the tasks, stay with
# `make test`: built and run under the sanitizers they would more than double CI's time.
SANITIZE_DIR ?= build-sanitize
SANITIZE_LAYERS := common spatial model algorithms fuzz kkt
sanitize: deps
	cmake -S . -B $(SANITIZE_DIR) -DCMAKE_BUILD_TYPE=Release -DTORQ_SANITIZE=ON $(CMAKE_FLAGS)
	cmake --build $(SANITIZE_DIR) -j$(JOBS) --target $(foreach layer,$(SANITIZE_LAYERS),torq_$(layer)_tests)
	cd $(SANITIZE_DIR) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/fuzz/leak_suppressions.txt \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --output-on-failure -j$(JOBS) -L '^($(subst $(eval) ,|,$(SANITIZE_LAYERS)))$$'

# libFuzzer targets of the readers, built with clang (README, "Fuzzing"), in build-fuzz/bin.
FUZZ_DIR ?= build-fuzz
# Debian's clang and its sanitizer and libFuzzer runtime, which only this target needs.
FUZZ_PACKAGES := clang libclang-rt-14-dev
fuzz: deps
	@$(MAKE) --no-print-directory deps APT_PACKAGES="$(FUZZ_PACKAGES)"
	cmake -S . -B $(FUZZ_DIR) -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ -DTORQ_FUZZ=ON
	cmake --build $(FUZZ_DIR) -j$(JOBS) --target torq_fuzz_seeds \
	  $(foreach reader,urdf srdf task state solution,torq_fuzz_$(reader))

# The long fuzzing (README, "Fuzzing"): each reader's target in turn for FUZZ_SECONDS, on
# a corpus in $(FUZZ_DIR)/corpus that later runs continue from; what a target finds is kept
# in $(FUZZ_DIR)/artifacts/READER/ and the run fails.
FUZZ_SECONDS ?= 900
FUZZ_READERS := urdf task srdf state solution
fuzz-campaign: fuzz
	@test -d $(FUZZ_DIR)/corpus || $(FUZZ_DIR)/bin/torq_fuzz_seeds $(FUZZ_DIR)/corpus
	@status=0; for reader in $(FUZZ_READERS); do \
	  mkdir -p $(FUZZ_DIR)/artifacts/$$reader; \
	  echo "== torq_fuzz_$$reader for $(FUZZ_SECONDS) s ($(FUZZ_DIR)/fuzz-$$reader.log)"; \
	  $(FUZZ_DIR)/bin/torq_fuzz_$$reader $(FUZZ_DIR)/corpus/$$reader \
	    -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 \
	    -artifact_prefix=$(FUZZ_DIR)/artifacts/$$reader/ > $(FUZZ_DIR)/fuzz-$$reader.log 2>&1 \
	    || { status=1; echo "torq_fuzz_$$reader found an input: $(FUZZ_DIR)/artifacts/$$reader"; }; \
	  grep -E "^Done|stat::number_of_executed_units" $(FUZZ_DIR)/fuzz-$$reader.log; done; \
	exit $$status

# The main job: the three reference tasks (FORMULATION.md) as shipped, the iiwa and the
# Every reference task with forward and with inverse dynamics defects, each with the solver
# and scaling that measured fastest on it (README, "Quick start"; TALOS's forward
# formulation converges only with the physical scaling), then all
# side by side and one page of torq view per robot (their paths are printed).
DEMO_DIR ?= $(BUILD_DIR)/demo
demo: deps
	$(MAKE) build
	@status=0; \
	solve() { name=$$1; dynamics=$$2; shift 2; \
	  echo "== torq solve tasks/$$name.yaml --dynamics $$dynamics $$*"; \
	  $(BUILD_DIR)/bin/torq solve tasks/$$name.yaml --dynamics $$dynamics \
	    --out $(DEMO_DIR)/$$name-$$dynamics "$$@" || status=1; echo; }; \
	solve iiwa_circle inverse --solver torq --scaling physical; \
	solve iiwa_circle forward --solver torq --scaling physical; \
	solve anymal_jump inverse --solver torq; solve anymal_jump forward --solver torq; \
	solve talos_jump inverse --solver torq --scaling physical; \
	solve talos_jump forward --solver torq --scaling physical; \
	echo "== the solutions side by side"; \
	$(BUILD_DIR)/bin/torq compare $(DEMO_DIR)/iiwa_circle-inverse/solution.json \
	  $(DEMO_DIR)/iiwa_circle-forward/solution.json $(DEMO_DIR)/anymal_jump-inverse/solution.json \
	  $(DEMO_DIR)/anymal_jump-forward/solution.json $(DEMO_DIR)/talos_jump-inverse/solution.json \
	  $(DEMO_DIR)/talos_jump-forward/solution.json || status=1; \
	echo; echo "== the reports: one page per robot (open them in a browser)"; \
	for name in iiwa_circle anymal_jump talos_jump; do \
	  $(BUILD_DIR)/bin/torq view $(DEMO_DIR)/$$name-inverse/solution.json \
	    $(DEMO_DIR)/$$name-forward/solution.json --out $(DEMO_DIR)/$$name.html || status=1; done; \
	exit $$status

# Full solves of the reference tasks: 18 configurations (Ipopt with both Hessians, torq's
# interior-point method), interleaved and repeated (over an hour in all).
SOLVE_REPETITIONS ?= 3
bench: deps
	$(MAKE) build
	$(BUILD_DIR)/bin/torq_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
	$(BUILD_DIR)/bin/torq_kkt_bench
	$(BUILD_DIR)/bin/torq_solve_bench --repetitions $(SOLVE_REPETITIONS)

# The paper's experiments at its settings (torq experiment all: 10 trials per timed run,
# 100-20 Hz, every barrier strategy, linear solver and Hessian of Table I): about a day on
# this 2-core machine, most of it Table I's 1680 solves (README, "Reproducing the paper's
# experiments"). Interrupted, the same command resumes; EXPERIMENT_JOBS > 1 is faster but
# the runs then share the cores, which the times show.
EXPERIMENTS_DIR ?= $(BUILD_DIR)/experiments
EXPERIMENT_JOBS ?= 1
experiments: deps
	$(MAKE) build
	$(BUILD_DIR)/bin/torq experiment all --resume --jobs $(EXPERIMENT_JOBS) --out $(EXPERIMENTS_DIR)

# Regenerates the bundled model files in models/ from the reference files in ../shared/robots.
models: deps
	$(MAKE) build
	$(BUILD_DIR)/bin/torq_make_models ../shared/robots models

clean:
	rm -rf $(BUILD_DIR)
