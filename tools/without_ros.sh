#!/usr/bin/env bash
# Run a command in an environment with no ROS at all: no ROS variables, no install/ overlay on the
# paths, and ROS modules blocked at import (tools/noros.py). Used for graspq_core's tests.
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
exec env -i HOME="$HOME" PATH="$ROOT/.venv/bin:/usr/local/bin:/usr/bin:/bin" \
  LANG="${LANG:-C.UTF-8}" TMPDIR="${TMPDIR:-/tmp}" CI="${CI:-}" \
  ${OPENBLAS_CORETYPE:+OPENBLAS_CORETYPE="$OPENBLAS_CORETYPE"} \
  ${OPENBLAS_L2_SIZE:+OPENBLAS_L2_SIZE="$OPENBLAS_L2_SIZE"} \
  ${GRASPQ_CACHE:+GRASPQ_CACHE="$GRASPQ_CACHE"} \
  _ROS_WHEELS_BOOTSTRAP_COMPLETE=1 PYTHONPATH="$ROOT/tools" MPLBACKEND=Agg "$@"
