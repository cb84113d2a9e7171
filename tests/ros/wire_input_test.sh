#!/usr/bin/env bash
# Bad input on the wire: mmvo_node warns, by name, about every kind of bad frame, skips it and keeps
# tracking the good ones. rosmaster on a free loopback port; cleans up after itself.
#   wire_input_test.sh BUILD_DIR
# MMVO_TEST_SLOWDOWN=K (default 1) waits K times longer (sanitizer builds). The node queues frames
# (`~policy queue`), so that no good frame is dropped however slow the build.
set -uo pipefail
build="${1:?usage: wire_input_test.sh BUILD_DIR}"
skip() { echo "[  SKIPPED ] wire_input_test: $*"; exit 0; }
fail() { echo "[  FAILED  ] wire_input_test: $*"; exit 1; }
slow="${MMVO_TEST_SLOWDOWN:-1}"
[[ "$slow" =~ ^[1-9][0-9]*$ ]] || fail "MMVO_TEST_SLOWDOWN must be a positive whole number, not '$slow'"
cv_param=()  # MMVO_TEST_OPENCV_THREADS=N (as for the C++ tests) goes to the node
if [ -n "${MMVO_TEST_OPENCV_THREADS:-}" ]; then cv_param=("_opencv_threads:=$MMVO_TEST_OPENCV_THREADS"); fi
command -v rosmaster >/dev/null || skip "no rosmaster (Debian: python3-rosmaster)"

work="$(mktemp -d /tmp/mmvo_wire.XXXXXX)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null; done
  sleep 1
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  rm -rf "$work"
}
trap cleanup EXIT

port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_IP=127.0.0.1 ROS_HOME="$work/ros" ROS_LOG_DIR="$work/ros/log"
rosmaster --core -p "$port" >"$work/master.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do bash -c "exec 3<>/dev/tcp/127.0.0.1/$port" 2>/dev/null && break; sleep 0.1; done

good=6
"$build/ros/mmvo_node" _imu_topic:= _policy:=queue "${cv_param[@]}" >"$work/node.log" 2>&1 &
node=$!
pids+=($node)
"$build/tests/ros/mmvo_test_odometry_recorder" /mmvo_node/odometry "$work/received.txt" $((good + 1)) $(( 60 * slow )) $(( 8 * slow )) \
  >"$work/recorder.log" 2>&1 &
recorder=$!
pids+=($recorder)
"$build/tests/ros/mmvo_test_wire_publisher" "$good" >"$work/publisher.log" 2>&1 || { cat "$work/publisher.log"; fail "the publisher failed"; }
wait "$recorder"
kill -0 "$node" 2>/dev/null || { cat "$work/node.log"; fail "mmvo_node is not running any more"; }
grep -v connected "$work/recorder.log"

status=0
expect() {  # expect "what" "regex"
  if grep -qE "$2" "$work/node.log"; then echo "warned: $1"; else echo "no warning for $1 (expected /$2/)"; status=1; fi
}
expect "frames before camera_info" "waiting for /camera/color/camera_info"
expect "an unsupported encoding" "unsupported encoding 'bayer_rggb8'"
expect "colour and depth sizes" "colour 640x480 and depth 320x240 differ"
expect "images of another size than the camera" "images are 320x240 but the camera is 640x480"
expect "depth without a valid pixel" "no valid depth pixel"
expect "a stamp going backwards" "is not after the previous frame's"
expect "camera_info changing in its skew" "camera_info changed .*keeps the calibration it started with"
expect "camera_info with fx = 1e-30" "camera_info: camera: fx = 1e-30 px is not within"
# Parameters of the wrong type, and a camera that is a device: a [FATAL] naming them, exit 2.
bad_node=0
fatal() {  # fatal "what" "regex" PARAM...
  local what="$1" regex="$2"
  shift 2
  bad_node=$((bad_node + 1))  # a node name of its own: the master keeps a node's private parameters
  "$build/ros/mmvo_node" __name:=mmvo_bad_$bad_node "$@" >"$work/bad.log" 2>&1
  local code=$?
  if [ "$code" -eq 2 ] && grep -qE "$regex" "$work/bad.log"; then
    echo "refused: $what"
  else
    echo "not refused as expected: $what (exit $code, expected /$regex/)"; cat "$work/bad.log"; status=1
  fi
}
fatal "_queue_size:=many" "FATAL.*~queue_size: must be an integer, got the string 'many'" _queue_size:=many
fatal "_publish_tf:=maybe" "FATAL.*~publish_tf: must be true or false, got the string 'maybe'" _publish_tf:=maybe
fatal "_sync_slop_s:=fast" "FATAL.*~sync_slop_s: must be a number, got the string 'fast'" _sync_slop_s:=fast
fatal "_imu_wait_ms:=abc" "FATAL.*~imu_wait_ms: must be a number, got the string 'abc'" _imu_wait_ms:=abc
fatal "_camera:=/dev/zero" "FATAL.*/dev/zero: ~camera is a character device" _camera:=/dev/zero
received=$(wc -l <"$work/received.txt")
# The good frames, and the one that waited for camera_info.
[ "$received" -ge "$good" ] || { echo "only $received poses for $good good frames"; status=1; }
[ "$status" -eq 0 ] || { cat "$work/node.log"; fail "see above"; }
echo "[       OK ] wire_input_test: every bad frame named and skipped, $received poses published, node still running"
