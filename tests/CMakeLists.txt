find_package(GTest REQUIRED)

# Test helpers shared by all test binaries (paths to the source tree and ../shared/data).
add_library(mmvo_test_support STATIC common/test_support.cc)
target_link_libraries(mmvo_test_support PUBLIC mmvo::mmvo GTest::gtest)
target_include_directories(mmvo_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mmvo_test_support PUBLIC
  MMVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MMVO_BINARY_DIR="${PROJECT_BINARY_DIR}")

# mmvo_add_test(<module> <file.cc> [LABELS l1 l2] [TIMEOUT s])
# One test binary per file, registered in CTest as "<module>/<name>".
function(mmvo_add_test module file)
  cmake_parse_arguments(ARG "" "TIMEOUT" "LABELS" ${ARGN})
  get_filename_component(name ${file} NAME_WE)
  set(target test_${module}_${name})
  add_executable(${target} ${file})
  target_link_libraries(${target} PRIVATE mmvo_test_support GTest::gtest_main)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-unused-parameter)
  add_test(NAME ${module}/${name} COMMAND ${target} WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set(labels unit ${module})
  if(ARG_LABELS)
    set(labels ${ARG_LABELS} ${module})
  endif()
  set(timeout 300)
  if(ARG_TIMEOUT)
    set(timeout ${ARG_TIMEOUT})
  endif()
  set_tests_properties(${module}/${name} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout})
endfunction()

foreach(module core config io eval synth features fef2 tracking map baseline pipeline)
  add_subdirectory(${module})
endforeach()

# find_package(mmvo) from an installed copy, as another project would use it.
add_test(NAME package/find_package_consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/run_consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(package/find_package_consumer PROPERTIES LABELS "package" TIMEOUT 600)
