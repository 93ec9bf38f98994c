# torq: top-level entry points. Every target installs what it needs first.
BUILD_DIR ?= build
JOBS ?= 2
# Extra CMake options, e.g. CMAKE_FLAGS=-DTORQ_WERROR=ON (as CI does).
CMAKE_FLAGS ?=
APT_PACKAGES := cmake g++ make pkg-config libeigen3-dev liburdfdom-dev libtinyxml2-dev \
  nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev libmujoco-dev \
  libqhull-dev coinor-libipopt-dev libyaml-cpp-dev

.PHONY: deps build test demo bench models clean

# Installs the Debian packages the build, tests, demo and benchmarks need. Quiet and
# quick when everything is already there.
deps:
	@missing=$$(for p in $(APT_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; done); \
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

demo: deps
	$(MAKE) build
	@for robot in iiwa14 anymal_b talos; do \
	  echo "== torq model info $$robot"; $(BUILD_DIR)/bin/torq model info $$robot || exit 1; echo; done

bench: deps
	$(MAKE) build
	$(BUILD_DIR)/bin/torq_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

# Regenerates the bundled model files in models/ from the reference files in ../shared/robots.
models: deps
	$(MAKE) build
	$(BUILD_DIR)/bin/torq_make_models ../shared/robots models

clean:
	rm -rf $(BUILD_DIR)
