# graspq: two commands on a fresh machine.
#   make demo   set up (first run installs everything), then run the main job
#   make test   set up, lint, then run every test
SHELL := /bin/bash
.DEFAULT_GOAL := help
IN_ENV := set -eo pipefail; source env.sh;
PYTEST_ARGS ?=

.PHONY: help setup demo lint test test-core test-ros bench clean

help:
	@echo "make demo   - set up and run the main job (rank, execute, bag) on the embedded default"
	@echo "make test   - set up, lint and run all tests"
	@echo "make lint   - ruff over the Python sources, mypy over graspq_core"
	@echo "make bench  - run the benchmarks and write bench/results.md"
	@echo "make setup  - only the set-up (venv, ROS 2 wheels, colcon build)"

setup:
	@bash tools/setup.sh

demo: setup
	@$(IN_ENV) python tools/demo.py

# ruff.toml and mypy.ini say what is checked; a finding fails the target (and so `make test`).
lint: setup
	@.venv/bin/ruff check .
	@.venv/bin/mypy

# The core's tests run with no ROS at all (tools/without_ros.sh); nodes and end-to-end with ROS.
test: lint
	@tools/without_ros.sh .venv/bin/python -m pytest -p noros graspq_core/tests $(PYTEST_ARGS)
	@$(IN_ENV) python -m pytest graspq_nodes/test test $(PYTEST_ARGS)

test-core: setup
	@tools/without_ros.sh .venv/bin/python -m pytest -p noros graspq_core/tests $(PYTEST_ARGS)

bench: setup
	@$(IN_ENV) python -m graspq_bench.run_all

clean:
	rm -rf build install log
