# Shared by run.sh, test.sh and benchmark scripts: install Debian packages if missing, build Release.
# Sourced, not executed.

MMVO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
MMVO_BUILD="${MMVO_BUILD:-$MMVO_ROOT/build}"

# Debian 12 packages MMVO needs to build, test and plot.
MMVO_PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libopencv-dev libopencv-contrib-dev libeigen3-dev libflann-dev
  libyaml-cpp-dev libspdlog-dev libgtest-dev libgmock-dev libceres-dev
  nlohmann-json3-dev libcli11-dev
  clang-format  # Debian 12's is clang-format 14: ctest tools/check_format (scripts/check_format.sh)
)

# The ROS 1 adapter (ros/: rosbag sequences, mmvo_node and its tests): Debian 12's ROS 1 (ros_comm
# 1.15). Installed with the rest unless MMVO_WITH_ROS=OFF is in the environment (then the adapter
# is not built either). rosbag's headers also need pluginlib, class_loader, rcpputils, rcutils and
# ament_index_cpp, which Debian ships for ROS 2 and ros_comm depends on.
MMVO_WITH_ROS="${MMVO_WITH_ROS:-AUTO}"
MMVO_ROS_PACKAGES=(
  libroscpp-dev librosbag-dev libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev
  libtf2-ros-dev libmessage-filters-dev libcv-bridge-dev libdiagnostic-msgs-dev libstd-msgs-dev
  pluginlib-dev libclass-loader-dev librcpputils-dev librcutils-dev libament-index-cpp-dev
  python3-rosmaster python3-roslaunch python3-rostopic python3-rosbag rosout iproute2
)
if [ "$MMVO_WITH_ROS" != "OFF" ]; then MMVO_PACKAGES+=("${MMVO_ROS_PACKAGES[@]}"); fi

# Only the benchmark report needs these (Debian's /usr/bin/python3 with numpy and matplotlib).
MMVO_REPORT_PACKAGES=(python3 python3-numpy python3-matplotlib)

mmvo_log() { printf '\033[1m[mmvo]\033[0m %s\n' "$*" >&2; }

# mmvo_install_deps [EXTRA_PACKAGE ...]: installs MMVO_PACKAGES and the extra ones if missing.
mmvo_install_deps() {
  local missing=()
  for pkg in "${MMVO_PACKAGES[@]}" "$@"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$pkg")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    return 0
  fi
  mmvo_log "installing Debian packages: ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then sudo="sudo"; else
      mmvo_log "error: not root and no sudo; install these packages first: ${missing[*]}"; return 1
    fi
  fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

mmvo_build() {
  local generator=()
  if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
  if [ ! -f "$MMVO_BUILD/CMakeCache.txt" ]; then
    cmake -S "$MMVO_ROOT" -B "$MMVO_BUILD" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
      -DMMVO_WITH_ROS="$MMVO_WITH_ROS" >/dev/null
  fi
  mmvo_log "building (Release) in $MMVO_BUILD"
  cmake --build "$MMVO_BUILD" --parallel "$(nproc)"
}
