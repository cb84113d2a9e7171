# Tests of the ROS 1 adapter (ros/), built when MMVO_WITH_ROS found ROS. Label `ros`.
foreach(name message_conversion_test bag_sequence_test bag_replay_test)
  mmvo_add_test(ros ${name}.cc LABELS unit ros)
  target_link_libraries(test_ros_${name} PRIVATE mmvo::ros)
endforeach()

# The two-host split (network namespaces; root): mmvo_node on one "host", rosmaster, the bag and
# the odometry consumer on the other.
add_executable(mmvo_test_odometry_recorder odometry_recorder.cc)
target_link_libraries(mmvo_test_odometry_recorder PRIVATE mmvo_ros mmvo_ros1::node)
# The script tests' timeouts: sanitizer builds play the bag MMVO_TEST_SLOWDOWN (scripts/check.sh: 20)
# times slower, and render and replay their reference several times slower too (the TSan run of
# two_host_test passed 900 s on a loaded machine).
set(mmvo_ros_script_timeout_two_host 900)
set(mmvo_ros_script_timeout_wire 600)
if(MMVO_SANITIZE)
  set(mmvo_ros_script_timeout_two_host 3600)
  set(mmvo_ros_script_timeout_wire 3600)
endif()
add_test(NAME ros/two_host_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/two_host_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(ros/two_host_test PROPERTIES LABELS "ros;network;threads" TIMEOUT ${mmvo_ros_script_timeout_two_host}
                     SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" FAIL_REGULAR_EXPRESSION "\\[  FAILED  \\]"
)

# Bad input on the wire (loopback): named warnings, frames skipped, the node keeps running.
add_executable(mmvo_test_wire_publisher wire_publisher.cc)
target_link_libraries(mmvo_test_wire_publisher PRIVATE mmvo_ros mmvo_ros1::node)
add_test(NAME ros/wire_input_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/wire_input_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(ros/wire_input_test PROPERTIES LABELS "ros;network;threads" TIMEOUT ${mmvo_ros_script_timeout_wire}
                     SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" FAIL_REGULAR_EXPRESSION "\\[  FAILED  \\]")

# The rosbag reader's fuzz target: replayed over its corpus here; a libFuzzer binary with
# MMVO_BUILD_FUZZERS (./scripts/check.sh, next to the other fuzz_<name> binaries).
add_library(mmvo_ros_fuzz_target STATIC bag_fuzz_target.cc)
target_link_libraries(mmvo_ros_fuzz_target PUBLIC mmvo_ros)
mmvo_add_test(ros bag_corpus_replay_test.cc LABELS unit ros)
target_link_libraries(test_ros_bag_corpus_replay_test PRIVATE mmvo_ros_fuzz_target)
if(MMVO_BUILD_FUZZERS)
  target_compile_options(mmvo_ros_fuzz_target PRIVATE -fsanitize=fuzzer-no-link)
  target_compile_options(mmvo_ros PRIVATE -fsanitize=fuzzer-no-link)
  add_executable(fuzz_rosbag ${PROJECT_SOURCE_DIR}/tests/ros/bag_fuzz_main.cc)
  target_link_libraries(fuzz_rosbag PRIVATE mmvo_ros_fuzz_target)
  target_link_options(fuzz_rosbag PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_rosbag PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endif()
