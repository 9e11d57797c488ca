# Source this file (bash) to get a shell with graspq on the path:  source env.sh
# It activates the project venv (ROS 2 Jazzy wheels, graspq_core) and the colcon install/ overlay
# (graspq_msgs, graspq_nodes). Run `make setup` (or make demo / make test) once before.
_graspq_root="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")" && pwd)"
if [ ! -x "$_graspq_root/.venv/bin/python" ] || [ ! -f "$_graspq_root/install/setup.bash" ]; then
  echo "graspq: not set up yet; run 'make setup' in $_graspq_root" >&2
  return 1 2>/dev/null || exit 1
fi
# shellcheck disable=SC1091
. "$_graspq_root/.venv/bin/activate"
export AMENT_PREFIX_PATH="$_graspq_root/.venv${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
export CMAKE_PREFIX_PATH="$_graspq_root/.venv${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
# colcon's setup scripts reference unset variables; relax nounset while sourcing them.
_graspq_u=$-; set +u
# shellcheck disable=SC1091
. "$_graspq_root/install/setup.bash"
case $_graspq_u in *u*) set -u ;; esac
export ROS_DISTRO=jazzy RMW_IMPLEMENTATION=rmw_fastrtps_cpp
# Keep discovery on this host unless the user says otherwise (no other hosts are reachable here).
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
unset _graspq_root _graspq_u
