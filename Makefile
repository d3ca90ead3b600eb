# hybridtrav: the README's commands. `make demo` and `make test` set up everything they need on a
# fresh Debian 12/13 machine run as root (apt packages, .venv with the pinned CPU torch, the build).
SHELL := /bin/bash
.DEFAULT_GOAL := help

PYTHON_SYSTEM ?= $(shell test -x /usr/bin/python3 && echo /usr/bin/python3 || command -v python3)
VENV          ?= .venv
PY            := $(VENV)/bin/python
BUILD_DIR     ?= build/dev
BUILD_TYPE    ?= Release
JOBS          ?= $(shell nproc)
TORCH_VERSION ?= 2.13.0
APT_PACKAGES  := build-essential cmake ninja-build pkg-config python3-dev python3-venv \
                 libeigen3-dev libpcl-dev libopencv-dev libgtest-dev pybind11-dev \
                 python3-rospy python3-rosmaster python3-rosgraph python3-roslaunch rosout \
                 python3-std-msgs python3-sensor-msgs python3-nav-msgs python3-geometry-msgs \
                 python3-tf2-ros python3-tf2-msgs
DEMO_OUT      ?= out/demo

.PHONY: help deps venv build test test-cpp test-sanitizers test-python test-consumer test-package test-fuzz fuzz bench demo clean

help:
	@echo "make demo   - set up everything and run the main job (outputs in $(DEMO_OUT))"
	@echo "make test   - set up everything and run all tests (gtest via ctest, pytest)"
	@echo "make bench  - run the benchmarks and write benchmarks/RESULTS.md"

# apt packages, installed only when one is missing (needs root, as on a fresh robot or CI machine).
deps:
	@missing=$$(for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing apt packages: $$missing"; \
	  export DEBIAN_FRONTEND=noninteractive; \
	  apt-get update -q && apt-get install -y -q --no-install-recommends $$missing; \
	fi

# The venv sees the system site-packages so that Debian's ROS 1 Python packages are importable too.
# The pinned CPU torch goes in first: an unpinned torch would pull a multi-GB CUDA build.
$(VENV)/.ready: pyproject.toml requirements-dev.txt
	$(PYTHON_SYSTEM) -m venv --system-site-packages $(VENV)
	$(PY) -m pip install -q "torch==$(TORCH_VERSION)"
	$(PY) tools/project_dependencies.py > $(VENV)/project-deps.txt
	$(PY) -m pip install -q -r $(VENV)/project-deps.txt -r requirements-dev.txt
	$(PY) tools/link_source_tree.py $(CURDIR)/python
	touch $@

venv: deps $(VENV)/.ready

# Development build: C++ library, gtest suites, benchmarks, and the _core module placed next to
# the Python sources (python/hybridtrav/), which the venv imports directly.
build: venv
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) \
	  -DHYBRIDTRAV_BUILD_TESTS=ON -DHYBRIDTRAV_BUILD_PYTHON=ON -DHYBRIDTRAV_BUILD_BENCHMARKS=ON \
	  -DHYBRIDTRAV_PYTHON_INPLACE=ON -DHYBRIDTRAV_WARNINGS_AS_ERRORS=ON -DPython_EXECUTABLE=$(abspath $(PY)) \
	  -DCMAKE_INSTALL_PREFIX=$(abspath $(BUILD_DIR))/install
	cmake --build $(BUILD_DIR) -j $(JOBS)

test-cpp: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

# The C++ tests again under AddressSanitizer + UndefinedBehaviorSanitizer, and the concurrency tests
# (label "concurrency") under ThreadSanitizer; separate build folders, no Python module.
SANITIZER_CMAKE := -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHYBRIDTRAV_BUILD_TESTS=ON -DHYBRIDTRAV_BUILD_PYTHON=OFF
test-sanitizers: deps
	cmake -S . -B build/asan $(SANITIZER_CMAKE) -DHYBRIDTRAV_SANITIZER=address
	cmake --build build/asan -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --test-dir build/asan --output-on-failure -j $(JOBS)
	cmake -S . -B build/tsan $(SANITIZER_CMAKE) -DHYBRIDTRAV_SANITIZER=thread
	cmake --build build/tsan -j $(JOBS) --target $$(ninja -C build/tsan -t targets all | \
	  sed -n 's/^\([a-z_]*concurrency[a-z_]*\): phony$$/\1/p' | grep -v '^cmake_' | sort -u)
	TSAN_OPTIONS=halt_on_error=1 ctest --test-dir build/tsan --output-on-failure -L concurrency --no-tests=ignore

# atheris harnesses (fuzz/), each for FUZZ_SECONDS from its seed corpus; fails on a crash. The
# documented longer run: `$(PY) fuzz/run_all.py --seconds 120 --results benchmarks/results/fuzzing.json`.
FUZZ_SECONDS ?= 8
fuzz test-fuzz: build
	$(PY) fuzz/run_all.py --seconds $(FUZZ_SECONDS) --seed 1

# The installed C++ package, consumed by a separate CMake project that knows only find_package.
test-consumer: build
	cmake --install $(BUILD_DIR) > /dev/null
	cmake -S examples/cpp_consumer -B $(BUILD_DIR)/consumer -G Ninja \
	  -DCMAKE_PREFIX_PATH=$(abspath $(BUILD_DIR))/install
	cmake --build $(BUILD_DIR)/consumer
	@! grep -qE '^(PCL|OpenCV|VTK)_DIR' $(BUILD_DIR)/consumer/CMakeCache.txt || \
	  { echo "the C++ consumer looked up PCL/OpenCV/VTK: the installed package leaks them"; exit 1; }
	$(BUILD_DIR)/consumer/cpp_consumer

test-python: build
	$(PY) -m pytest -q tests/python

# `pip install .` into a fresh venv, from the sdist, as a user would.
test-package: venv
	tools/check_package.sh $(PYTHON_SYSTEM) $(TORCH_VERSION)

test: test-cpp test-consumer test-python test-sanitizers test-package test-fuzz

bench: build
	$(PY) benchmarks/run.py --build-dir $(BUILD_DIR) --results benchmarks/RESULTS.md

demo: build
	$(PY) -m hybridtrav demo --out $(DEMO_OUT) --overwrite

clean:
	rm -rf build out python/hybridtrav/_core*.so
