# Two jobs a person runs (README): `make conform` and `make test`.
# Both install what they need first, so they work on a fresh machine.
SYSTEM_PYTHON ?= python3
# Debian's own python3 refuses pip ("externally-managed-environment", PEP 668): where
# the interpreter is so marked and no virtual environment is active, everything goes
# into a virtual environment in .venv, which setup makes (python3-venv from apt).
ifndef PYTHON
PYTHON := $(shell $(SYSTEM_PYTHON) -c 'import os, sys, sysconfig; \
  managed = os.path.exists(os.path.join(sysconfig.get_path("stdlib"), "EXTERNALLY-MANAGED")); \
  print(".venv/bin/python" if managed and sys.prefix == sys.base_prefix else sys.executable)')
endif
VENV = $(filter .venv/bin/python,$(PYTHON))
# Long steps run through this: a bar on a terminal, a line a minute in CI logs, the
# full output in build/logs/ (shown when the step fails).
STEP = $(SYSTEM_PYTHON) tools/with_progress.py
REPORT ?= reports/latest
# A `tracer bench --json` file for `make conform` to show (none by default: "not run").
BENCH ?=
APT_PACKAGES = libllvm19 chromium chromium-driver clang-format valgrind $(if $(VENV),python3-venv)
SETUP_STAMP = build/.setup-done

.PHONY: setup conform test pytest lint format sanitize mutation

# Debian's libllvm19 lets Mitsuba's llvm_ad_rgb variant run (libLLVM 14/15 fail);
# chromium drives the report's browser test.
$(SETUP_STAMP): pyproject.toml CMakeLists.txt
	@if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	  missing=$$(for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	  if [ -n "$$missing" ]; then \
	    echo "apt-get: installing" $$missing "(waits up to 300 s for a held dpkg lock)"; \
	    apt-get -o DPkg::Lock::Timeout=300 update -qq && DEBIAN_FRONTEND=noninteractive \
	      apt-get -o DPkg::Lock::Timeout=300 install -y -qq $$missing >/dev/null; \
	  fi; \
	fi
	@if [ -n "$(VENV)" ] && [ ! -x .venv/bin/python ]; then \
	  echo "$(SYSTEM_PYTHON) is externally managed (PEP 668): making .venv"; \
	  $(SYSTEM_PYTHON) -m venv .venv; \
	fi
	$(PYTHON) -m pip install -q --upgrade pip
	@# The build back-end and tools installed here, so the editable install builds without
	@# isolation into build/<wheel tag>, the folder .ci/wheel-check's wheel build then reuses
	@# (an isolated build compiles the core afresh: about 5 minutes on 2 busy cores).
	$(PYTHON) -m pip install -q "scikit-build-core>=0.10" "nanobind>=2.0" "cmake>=3.18" ninja
	@# About 200 s on 2 cores: the core's build and Mitsuba's wheels.
	$(STEP) "pip install -e ." -- $(PYTHON) -m pip install --no-build-isolation -e ".[reference,harness,test]"
	@mkdir -p build && touch $(SETUP_STAMP)

setup: $(SETUP_STAMP)

# The hard-case table goes into the report folder first and is named, so the report
# shows it (exit 0 or 1: the table was written; else its section says "not run"), as is
# BENCH when given; either failing fails the job, but the report is written all the same.
conform: setup
	mkdir -p $(REPORT)
	hard=0; $(PYTHON) -m harness.hardcases --json $(REPORT)/hard-cases.json || hard=$$?; \
	case $$hard in 0|1) table="--hard-cases $(REPORT)/hard-cases.json";; *) table="";; esac; \
	$(PYTHON) -m harness.cli conform --report $(REPORT) $$table $(if $(BENCH),--bench $(BENCH)) && exit $$hard

test: setup lint pytest sanitize

pytest: setup
	$(PYTHON) -m pytest -n 2 --junitxml=build/junit.xml

# The C++ core under AddressSanitizer + UndefinedBehaviorSanitizer (the C++
# smoke driver, then the tracer's tests against a sanitized extension in a
# clean venv) and under valgrind memcheck (the smoke driver's renders).
SAN = build/sanitize
SAN_ENV = LD_PRELOAD="$$(gcc -print-file-name=libasan.so) $$(gcc -print-file-name=libubsan.so)" \
	ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
sanitize: setup
	cmake -S . -B $(SAN) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRACER_SANITIZE=ON \
	  -DTRACER_BUILD_TESTS=ON -DPython_EXECUTABLE=$$(command -v $(PYTHON)) >/dev/null
	$(STEP) "sanitizer build" -- cmake --build $(SAN)
	$(SAN)/core_tests
	cmake -S . -B build/valgrind -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRACER_BUILD_TESTS=ON \
	  -DPython_EXECUTABLE=$$(command -v $(PYTHON)) >/dev/null
	$(STEP) "valgrind build" -- cmake --build build/valgrind --target core_tests
	valgrind --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite -q build/valgrind/core_tests
	rm -rf $(SAN)/pkg && mkdir -p $(SAN)/pkg/tracer
	cp tracer/*.py $(SAN)/pkg/tracer/ && cp $(SAN)/_core*.so $(SAN)/pkg/tracer/
	test -x $(SAN)/venv/bin/python || $(PYTHON) -m venv $(SAN)/venv
	$(SAN)/venv/bin/pip install -q numpy pillow OpenEXR plyfile openimageio tifffile pytest hypothesis
	cd $(SAN) && $(SAN_ENV) PYTHONPATH=pkg:$(CURDIR) TRACER_FUZZ_EXAMPLES=200 venv/bin/python \
	  -m pytest $(CURDIR)/tests/tracer -q -p no:cacheprovider --import-mode=importlib

# The mutation score of the C++ core (harness/mutation; hours on 2 cores, outside CI):
# MUTANTS compiling mutants, a seed drawn and printed unless MUTATION_SEED is given.
MUTANTS ?= 200
mutation: setup
	$(PYTHON) -m harness.mutation --count $(MUTANTS) $(if $(MUTATION_SEED),--seed $(MUTATION_SEED)) \
	  --json build/mutation.json

lint: setup
	$(PYTHON) -m ruff check .
	$(PYTHON) -m ruff format --check .
	clang-format --dry-run --Werror tracer/src/*.h tracer/src/*.cpp tests/cpp/*.h tests/cpp/*.cpp
	bash .ci/check-subjects

format:
	$(PYTHON) -m ruff format .
	$(PYTHON) -m ruff check --fix .
	clang-format -i tracer/src/*.h tracer/src/*.cpp tests/cpp/*.h tests/cpp/*.cpp
