# Two jobs a person runs (README): `make conform` and `make test`.
# Both install what they need first, so they work on a fresh machine.
PYTHON ?= python3
REPORT ?= reports/latest
APT_PACKAGES = libllvm19 chromium chromium-driver clang-format
SETUP_STAMP = build/.setup-done

.PHONY: setup conform test lint format sanitize

# Debian's libllvm19 lets Mitsuba's llvm_ad_rgb variant run (libLLVM 14/15 fail);
# chromium drives the report's browser test.
$(SETUP_STAMP): pyproject.toml CMakeLists.txt
	@if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	  missing=$$(for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	  if [ -n "$$missing" ]; then \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null; \
	  fi; \
	fi
	$(PYTHON) -m pip install -q --upgrade pip
	$(PYTHON) -m pip install -q -e ".[reference,harness,test]"
	@mkdir -p build && touch $(SETUP_STAMP)

setup: $(SETUP_STAMP)

conform: setup
	tracer conform --report $(REPORT)

test: setup lint
	$(PYTHON) -m pytest -n 2 --junitxml=build/junit.xml

lint: setup
	$(PYTHON) -m ruff check .
	$(PYTHON) -m ruff format --check .
	clang-format --dry-run --Werror tracer/src/*.h tracer/src/*.cpp

format:
	$(PYTHON) -m ruff format .
	$(PYTHON) -m ruff check --fix .
	clang-format -i tracer/src/*.h tracer/src/*.cpp
