# make demo  - the main job: wire self-check, the simulator, a match, and the learned move
#              (policies/move.ron) compared with pd_move and the time-optimal move
# make test  - what CI runs: setup, the whole test suite, fmt and clippy
# make bench - criterion benchmarks
# make soak  - not CI: simulator and two AIs for 30 minutes of real time, memory sampled (SOAK_MINUTES)
# make setup - system packages, the Python LCM client used by the interop tests, the Python
#              package's build and test tools (maturin, pytest), and the browser test's driver
#              (playwright-core, driving Debian's chromium)
# make python - the Python package `stp` as a wheel in target/wheels (pip install it)
# make python-test - the wheel built, installed into a fresh venv, and its tests run (in make test)
# make sweep-cluster - not CI: a Ray cluster of two nodes on this machine (loopback), a sweep of
#              four matches sent to it by its address, the cluster stopped (`ray stop` stops
#              every Ray of this user on the machine)

SHELL := /bin/bash
APT_PACKAGES := liblcm-dev liblcm-bin libglib2.0-dev pkg-config gcc chromium
BROWSER_TEST := view/tests/browser
VENV := .venv
PY_LCM := lcm==1.5.3
PY_TOOLS := maturin==1.16.0
# What the Python package's tests run on: a fresh venv, the wheel and these.
PY_TEST_PACKAGES := numpy==2.4.6 gymnasium==1.4.0 pytest==9.2.0 ray==2.60.0
PY_TEST_VENV := target/python-test-venv
# The deep-RL baseline's venv (CPU use of PyPI's torch, which brings CUDA's libraries: about
# 5 GB), kept outside the checkout so that one install serves every clone.
BASELINE_VENV ?= $(HOME)/.cache/stp-baseline-venv
BASELINE_PACKAGES := torch==2.15.0 stable-baselines3==2.9.2 $(PY_TEST_PACKAGES)
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: setup test demo bench soak fmt clippy python python-test sweep-cluster

setup:
	@missing=""; for p in $(APT_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "setup: installing$$missing"; \
	  $(SUDO) apt-get update -qq && $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null; \
	fi
	@if ! $(VENV)/bin/python -c "import lcm" 2>/dev/null; then \
	  echo "setup: creating $(VENV) with $(PY_LCM)"; \
	  python3 -m venv $(VENV) && $(VENV)/bin/pip install -q $(PY_LCM); \
	fi
	@if ! $(VENV)/bin/maturin --version >/dev/null 2>&1; then \
	  echo "setup: installing $(PY_TOOLS) into $(VENV)"; \
	  $(VENV)/bin/pip install -q $(PY_TOOLS); \
	fi
	@if ! $(BASELINE_VENV)/bin/python -c "import torch, stable_baselines3, gymnasium, pytest" 2>/dev/null; then \
	  echo "setup: creating $(BASELINE_VENV) with torch and stable-baselines3 (about 5 GB, once)"; \
	  rm -rf $(BASELINE_VENV) && python3 -m venv $(BASELINE_VENV) && $(BASELINE_VENV)/bin/pip install -q $(BASELINE_PACKAGES); \
	fi
	@if [ ! -d $(BROWSER_TEST)/node_modules/playwright-core ]; then \
	  echo "setup: installing playwright-core for the browser test"; \
	  npm ci --prefix $(BROWSER_TEST) --no-audit --no-fund --loglevel=error --omit-lockfile-registry-resolved; \
	fi

test: setup
	cargo fmt --all -- --check
	cargo clippy --workspace --all-targets -- -D warnings
	cargo test --workspace
	node --test $(BROWSER_TEST)/view.test.mjs
	$(MAKE) --no-print-directory python-test

python: setup
	$(VENV)/bin/maturin build --release -m python/Cargo.toml --out target/wheels
	@echo "python: pip install target/wheels/stp-*.whl (Python >= 3.10)"

# The dev profile shares the build of `cargo test`, so the wheel takes seconds after it.
python-test: setup
	rm -rf target/wheels-test $(PY_TEST_VENV)
	$(VENV)/bin/maturin build --profile dev -m python/Cargo.toml --out target/wheels-test
	python3 -m venv $(PY_TEST_VENV)
	$(PY_TEST_VENV)/bin/pip install -q $(PY_TEST_PACKAGES) target/wheels-test/stp-*.whl
	$(BASELINE_VENV)/bin/pip install -q --force-reinstall --no-deps target/wheels-test/stp-*.whl
	STP_BIN=target/debug/stp STP_BASELINE_PYTHON=$(BASELINE_VENV)/bin/python \
	  $(PY_TEST_VENV)/bin/python -m pytest -q -p no:cacheprovider python/tests

demo: setup
	cargo run --quiet --release -p stp-cli -- selfcheck
	cargo run --quiet --release -p stp-cli -- sim --url memq:// --realism realistic --seconds 2
	cargo run --quiet --release -p stp-cli -- match --minutes 1 --seed 1 --json target/demo-match.json
	cargo run --quiet --release -p stp-cli -- compare --moves 60 --matches 1 --minutes 2 --json target/demo-compare.json
	@echo "demo: match report target/demo-match.json, move comparison target/demo-compare.json"

bench: setup
	cargo bench --workspace

SOAK_MINUTES ?= 30
soak: setup
	cargo build --release -p stp-cli
	python3 tests/soak.py --minutes $(SOAK_MINUTES) --json target/soak.json

sweep-cluster: python-test
	@export RAY_AUTH_MODE=token PATH="$(CURDIR)/$(PY_TEST_VENV)/bin:$$PATH"; \
	ray start --head --port 6380 --node-ip-address 127.0.0.1 --num-cpus 1 --include-dashboard false >/dev/null && \
	ray start --address 127.0.0.1:6380 --node-ip-address 127.0.0.1 --num-cpus 1 >/dev/null && \
	python -c "import ray; ray.init(address='127.0.0.1:6380', log_to_driver=False); print('sweep-cluster:', len(ray.nodes()), 'nodes,', ray.cluster_resources().get('CPU'), 'CPUs')" && \
	python -m stp.sweep match --seeds 1-4 --args "--minutes 0.5" --address 127.0.0.1:6380 \
	  --stp target/debug/stp --out target/sweep-cluster; \
	status=$$?; ray stop >/dev/null; exit $$status
