find_package(GTest REQUIRED)

# Test helpers shared by all test binaries (paths to the source tree and ../shared/data).
add_library(mmvo_test_support STATIC common/test_support.cc)
target_link_libraries(mmvo_test_support PUBLIC mmvo::mmvo GTest::gtest)
target_include_directories(mmvo_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mmvo_test_support PUBLIC
  MMVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MMVO_BINARY_DIR="${PROJECT_BINARY_DIR}")

# mmvo_add_test(<module> <file.cc> [LABELS l1 l2] [TIMEOUT s] [SKIPPABLE] [DATASET_CASES gtest-filter] [COST s])
# One test binary per file, registered in CTest as "<module>/<name>".
#  SKIPPABLE: the binary's cases skip together (GTEST_SKIP when ../shared/data or a tool is missing);
#    ctest then reports "Skipped", never a pass. CTest marks a matching test skipped whatever its exit
#    code, so only binaries whose cases all skip together may say so.
#  COST: its seconds on the 2-core machine, so that ctest starts the longest tests first even in a
#    fresh build without cost data (CI): they run beside the short ones, not after them.
#  DATASET_CASES: the cases matching the filter need ../shared/data; they run as their own test
#    "<module>/<name>_dataset" (label `dataset`, skippable) and the rest as "<module>/<name>".
# .ci/run fails when ../shared/data exists and a `dataset` test skipped.
function(mmvo_add_test module file)
  cmake_parse_arguments(ARG "SKIPPABLE" "TIMEOUT;DATASET_CASES;COST" "LABELS" ${ARGN})
  get_filename_component(name ${file} NAME_WE)
  set(target test_${module}_${name})
  add_executable(${target} ${file})
  target_link_libraries(${target} PRIVATE mmvo_test_support GTest::gtest_main)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-unused-parameter)
  set(labels unit ${module})
  if(ARG_LABELS)
    set(labels ${ARG_LABELS} ${module})
  endif()
  set(timeout 300)
  if(ARG_TIMEOUT)
    set(timeout ${ARG_TIMEOUT})
  endif()
  if(MMVO_SANITIZE)
    math(EXPR timeout "${timeout} * 10")  # sanitizer builds run several times slower
  endif()
  set(skip_regex "\\[  SKIPPED \\]")
  if(ARG_DATASET_CASES)
    add_test(NAME ${module}/${name} COMMAND ${target} --gtest_filter=-${ARG_DATASET_CASES}
             WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    add_test(NAME ${module}/${name}_dataset COMMAND ${target} --gtest_filter=${ARG_DATASET_CASES}
             WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    set_tests_properties(${module}/${name}_dataset PROPERTIES LABELS "dataset;${module}" TIMEOUT ${timeout}
                         SKIP_REGULAR_EXPRESSION "${skip_regex}")
  else()
    add_test(NAME ${module}/${name} COMMAND ${target} WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  endif()
  set_tests_properties(${module}/${name} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout})
  if(ARG_SKIPPABLE)
    set_tests_properties(${module}/${name} PROPERTIES SKIP_REGULAR_EXPRESSION "${skip_regex}")
  endif()
  if(ARG_COST)
    set_tests_properties(${module}/${name} PROPERTIES COST ${ARG_COST})
  endif()
endfunction()

foreach(module core config io eval synth features fef2 imu estimation map reloc tracking baseline pipeline fuzz)
  add_subdirectory(${module})
endforeach()
if(MMVO_ROS_BUILT)
  add_subdirectory(ros)  # the ROS 1 adapter (label `ros`)
endif()

# find_package(mmvo) from an installed copy, as another project would use it.
add_test(NAME package/find_package_consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/run_consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(package/find_package_consumer PROPERTIES LABELS "package" TIMEOUT 600)

# The module graph from the #include lines has no cycle (scripts/check_modules.sh), and the check
# fails on a tree that has one.
add_test(NAME tools/check_modules
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_modules_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(tools/check_modules PROPERTIES LABELS "unit;tools" TIMEOUT 120)

# scripts/bounce_sequence.sh (the recorded-revisit benchmark's input) on a made-up folder.
add_test(NAME tools/bounce_sequence
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/bounce_sequence_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(tools/bounce_sequence PROPERTIES LABELS "unit;tools" TIMEOUT 60)

# The sources are formatted as .clang-format says (scripts/check_format.sh, clang-format 14).
add_test(NAME tools/check_format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(tools/check_format PROPERTIES LABELS "unit;tools" TIMEOUT 300)
