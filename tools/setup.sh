#!/usr/bin/env bash
# Set up graspq on this machine: venv, pinned dependencies (ROS 2 Jazzy from wheels), the CMake
# include-path fix the wheels need, colcon build of graspq_msgs and graspq_nodes (and of tf2_msgs
# and control_msgs where the distribution lacks them), editable graspq_core. Idempotent: each stage is skipped when the stamp of its inputs is unchanged, so a
# second run costs a few seconds.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="$ROOT/.venv"
PY="${PYTHON:-python3}"
cd "$ROOT"

log() { printf '[setup] %s\n' "$*" >&2; }
stamp_of() { cat "$@" 2>/dev/null | sha256sum | cut -d' ' -f1; }

# 1. venv
if [ ! -x "$VENV/bin/python" ]; then
  log "creating $VENV with $($PY --version 2>&1)"
  "$PY" -m venv "$VENV"
fi

# 2. Python dependencies (pinned; lock.txt pins the transitive ones)
req_files=(requirements/core.txt requirements/ros.txt requirements/dev.txt requirements/ray.txt requirements/lock.txt graspq_core/pyproject.toml bench/pyproject.toml)
req_stamp="$(stamp_of "${req_files[@]}")"
if [ "$(cat "$VENV/.graspq-requirements" 2>/dev/null)" != "$req_stamp" ]; then
  log "installing pinned requirements (first run: a few minutes)"
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check --upgrade "pip==25.3" "setuptools==80.9.0" wheel
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check \
    -c requirements/lock.txt -r requirements/core.txt -r requirements/ros.txt -r requirements/dev.txt \
    -r requirements/ray.txt
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e graspq_core -e bench
  echo "$req_stamp" > "$VENV/.graspq-requirements"
  rm -f "$VENV/.graspq-cmake-fixed"
fi

# 3. The wheels' exported CMake targets name the include dirs of the machine that built them.
if [ ! -f "$VENV/.graspq-cmake-fixed" ]; then
  py_inc="$("$VENV/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["include"])')"
  np_inc="$("$VENV/bin/python" -c 'import numpy; print(numpy.get_include())')"
  n=0
  while IFS= read -r -d '' f; do
    sed -i -e "s#/opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include#${np_inc}#g" \
           -e "s#/opt/python/cp311-cp311/include/python3.11#${py_inc}#g" "$f"
    n=$((n + 1))
  done < <(grep -lZ '/opt/python/cp311-cp311' "$VENV"/share/*/cmake/*.cmake 2>/dev/null || true)
  log "fixed include paths in $n exported CMake files"
  touch "$VENV/.graspq-cmake-fixed"
fi

# 4. Interface packages of the robot stack that the distribution may lack (the pip wheels have no
# tf2_msgs or control_msgs): built here from upstream's definitions (upstream_interfaces/README.md)
# only when no ament prefix outside this checkout provides them, as `ros2 pkg prefix` would find
# them (the packages resource of the ament index on AMENT_PREFIX_PATH, and the venv's). On a full
# ROS install the system's packages are used and ours are not built.
provided_elsewhere() {
  local pkg="$1" prefix
  local -a prefixes
  IFS=: read -ra prefixes <<< "${AMENT_PREFIX_PATH:-}:$VENV"
  for prefix in "${prefixes[@]}"; do
    case "$prefix" in ''|"$ROOT/install"|"$ROOT/install/"*) continue ;; esac
    if [ -f "$prefix/share/ament_index/resource_index/packages/$pkg" ]; then
      echo "$prefix"
      return 0
    fi
  done
  return 1
}
packages=(graspq_msgs graspq_nodes)
for pkg in tf2_msgs control_msgs; do
  if prefix="$(provided_elsewhere "$pkg")"; then
    log "$pkg: using the distribution's ($prefix)"
    # an earlier build of ours would shadow it in the install/ overlay
    rm -rf "$ROOT/install/$pkg" "$ROOT/build/$pkg"
  else
    packages+=("upstream_interfaces/$pkg")
  fi
done

# 5. colcon build of the ROS packages into install/
mkdir -p "$ROOT/log"
src_stamp="$( (find "${packages[@]}" -type f -not -path '*/__pycache__/*' -not -name '*.pyc' -print0 \
  | sort -z | xargs -0 sha256sum; echo "$req_stamp ${packages[*]}") | sha256sum | cut -d' ' -f1)"
if [ "$(cat "$ROOT/install/.graspq-sources" 2>/dev/null)" != "$src_stamp" ]; then
  log "colcon build ${packages[*]##*/}"
  (
    export PATH="$VENV/bin:$PATH" VIRTUAL_ENV="$VENV"
    export CMAKE_PREFIX_PATH="$VENV" AMENT_PREFIX_PATH="$VENV"
    "$VENV/bin/colcon" --log-base "$ROOT/log" build \
      --base-paths "${packages[@]}" \
      --build-base "$ROOT/build" --install-base "$ROOT/install" \
      --event-handlers console_cohesion- status- summary+ \
      --cmake-args -DPython3_EXECUTABLE="$VENV/bin/python" -DBUILD_TESTING=OFF \
      > "$ROOT/log/colcon-build.txt" 2>&1 || { mkdir -p "$ROOT/log"; cat "$ROOT/log/colcon-build.txt" >&2; exit 1; }
  ) || { log "colcon build failed (log/colcon-build.txt)"; exit 1; }
  echo "$src_stamp" > "$ROOT/install/.graspq-sources"
fi
log "ready: source env.sh"
