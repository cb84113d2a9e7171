#!/usr/bin/env bash
# The front-end / back-end split across two hosts, on one machine: two network namespaces joined by
# a veth pair. Host A runs rosmaster, plays a synthetic bag and records the odometry; host B runs
# mmvo_node. Every pose received must equal mmvo_replay's trajectory of the same bag (1e-6 m,
# 1e-6 in the quaternion) for the frames the node did not drop; prints the latency the node
# measured. Skips (exit 0 with "[  SKIPPED ]") where namespaces cannot be made; cleans up after itself.
#   two_host_test.sh BUILD_DIR
# MMVO_TEST_SLOWDOWN=K (default 1) plays the bag K times slower and waits K times longer: for
# sanitizer builds (./scripts/check.sh runs its suites with K = 20).
set -uo pipefail
build="${1:?usage: two_host_test.sh BUILD_DIR}"
skip() { echo "[  SKIPPED ] two_host_test: $*"; exit 0; }
fail() { echo "[  FAILED  ] two_host_test: $*"; exit 1; }
slow="${MMVO_TEST_SLOWDOWN:-1}"
[[ "$slow" =~ ^[1-9][0-9]*$ ]] || fail "MMVO_TEST_SLOWDOWN must be a positive whole number, not '$slow'"
# MMVO_TEST_OPENCV_THREADS=N (as for the C++ tests) goes to every program started here.
cv_flag=() cv_param=()
if [ -n "${MMVO_TEST_OPENCV_THREADS:-}" ]; then
  cv_flag=(--opencv-threads "$MMVO_TEST_OPENCV_THREADS") cv_param=("_opencv_threads:=$MMVO_TEST_OPENCV_THREADS")
fi

[ "$(id -u)" -eq 0 ] || skip "needs root to create network namespaces (ip netns)"
command -v ip >/dev/null || skip "no 'ip' (iproute2)"
for tool in rosmaster rosbag; do command -v "$tool" >/dev/null || skip "no '$tool' (Debian: python3-rosmaster, python3-rosbag)"; done

id="$$"
ns_a="mmvo_a_$id" ns_b="mmvo_b_$id"
veth_a="mva$id" veth_b="mvb$id"
work="$(mktemp -d /tmp/mmvo_two_host.XXXXXX)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null; done
  sleep 1
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  ip netns pids "$ns_a" 2>/dev/null | xargs -r kill -KILL 2>/dev/null
  ip netns pids "$ns_b" 2>/dev/null | xargs -r kill -KILL 2>/dev/null
  ip netns del "$ns_a" 2>/dev/null
  ip netns del "$ns_b" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT

ip netns add "$ns_a" 2>/dev/null || skip "cannot create network namespaces here ('ip netns add' failed)"
ip netns add "$ns_b" || fail "ip netns add $ns_b"
ip link add "$veth_a" type veth peer name "$veth_b" || skip "cannot create a veth pair here"
ip link set "$veth_a" netns "$ns_a" && ip link set "$veth_b" netns "$ns_b" || fail "moving the veth ends"
ip -n "$ns_a" addr add 10.231.0.1/24 dev "$veth_a" && ip -n "$ns_b" addr add 10.231.0.2/24 dev "$veth_b" || fail "addresses"
for ns in "$ns_a" "$ns_b"; do ip -n "$ns" link set lo up; done
ip -n "$ns_a" link set "$veth_a" up && ip -n "$ns_b" link set "$veth_b" up || fail "links up"

frames=90
port=11311  # the namespaces are new: every port is free
export ROS_MASTER_URI="http://10.231.0.1:$port" ROS_HOME="$work/ros" ROS_LOG_DIR="$work/ros/log"
on_a() { ip netns exec "$ns_a" env ROS_IP=10.231.0.1 "$@"; }
on_b() { ip netns exec "$ns_b" env ROS_IP=10.231.0.2 "$@"; }

# The recording and the reference trajectory (bundle adjustment inline on both sides, and the time
# budget on its nominal clock, which live input would otherwise measure: deterministic).
"$build/apps/mmvo_synth" --layout rosbag --out "$work/handheld.bag" --frames "$frames" --quiet "${cv_flag[@]}" || fail "mmvo_synth"
"$build/apps/mmvo_replay" "$work/handheld.bag" --out "$work/reference.txt" --set tracker.map.ba.thread=inline \
  "${cv_flag[@]}" --no-progress --log-level warn >"$work/replay.log" 2>&1 || { cat "$work/replay.log"; fail "mmvo_replay"; }

on_a rosmaster --core -p "$port" >"$work/master.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do on_a bash -c "exec 3<>/dev/tcp/10.231.0.1/$port" 2>/dev/null && break; sleep 0.1; done
on_b bash -c "exec 3<>/dev/tcp/10.231.0.1/$port" 2>/dev/null || fail "rosmaster on host A is not reachable from host B"

on_b "$build/ros/mmvo_node" _set:="tracker.map.ba.thread=inline;tracker.budget.clock=nominal" _imu_wait_ms:=1000 "${cv_param[@]}" \
  >"$work/node.log" 2>&1 &
pids+=($!)
on_a "$build/tests/ros/mmvo_test_odometry_recorder" /mmvo_node/odometry "$work/received.txt" "$frames" $(( 90 * slow )) $(( 10 * slow )) \
  >"$work/recorder.log" 2>&1 &
recorder=$!
pids+=($recorder)
for _ in $(seq $(( 150 * slow ))); do grep -q connected "$work/recorder.log" && break; sleep 0.1; done
grep -q connected "$work/recorder.log" || { cat "$work/node.log"; fail "the recorder on host A never saw mmvo_node's odometry"; }

# 0.2x: the node keeps up on a loaded 2-core machine, so nothing should drop; -d: subscribers connect first.
start=$(date +%s.%N)
rate=$(awk -v k="$slow" 'BEGIN { printf "%g", 0.2 / k }')
on_a rosbag play -q -d 2 -r "$rate" "$work/handheld.bag" >"$work/play.log" 2>&1 || { cat "$work/play.log"; fail "rosbag play"; }
wait "$recorder"
awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "played and received in %.1f s\n", b - a }'
cat "$work/recorder.log" | grep -v connected

# Compare by stamp: every received pose against the reference.
awk -v tol=1e-6 '
  FNR == NR { if ($1 !~ /^#/) ref[$1] = $0; next }
  { n++; if (!($1 in ref)) { missing++; next }
    split(ref[$1], r, " ");
    for (i = 2; i <= 8; i++) { d = $i - r[i]; if (d < 0) d = -d; if (d > tol) { bad++; if (bad <= 3) print "differs at " $1 ": " $0 " vs " ref[$1]; break } } }
  END { printf "compared %d poses: %d differ, %d not in the reference\n", n, bad, missing; exit (n == 0 || bad > 0 || missing > 0) }
' "$work/reference.txt" "$work/received.txt" || { tail -20 "$work/node.log"; fail "odometry differs from mmvo_replay's trajectory"; }
received=$(wc -l <"$work/received.txt")
dropped=$(sed -n 's/.*dropped \([0-9]*\),.*/\1/p' "$work/recorder.log")
[ "$received" -ge $(( frames * 9 / 10 )) ] || fail "only $received of $frames poses arrived"
echo "[       OK ] two_host_test: $received of $frames poses over the veth pair equal mmvo_replay's (node dropped ${dropped:-?})"
