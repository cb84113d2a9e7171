cmake_minimum_required(VERSION 3.16)
project(mmvo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(MMVO_BUILD_TESTS "Build the test suite" ON)
option(MMVO_BUILD_APPS "Build the command-line tools" ON)
# Sanitizer variants (./scripts/check.sh builds them next to the Release build):
#   address: AddressSanitizer + UndefinedBehaviorSanitizer (any undefined behaviour aborts);
#   thread:  ThreadSanitizer.
set(MMVO_SANITIZE "" CACHE STRING "'' (none), 'address' (ASan + UBSan) or 'thread' (TSan)")
# The ROS 1 adapter in ros/ (rosbag sequences, mmvo_node): AUTO builds it when Debian's ROS 1
# development packages are installed. libmmvo itself never depends on ROS.
set(MMVO_WITH_ROS AUTO CACHE STRING "ROS 1 adapter: AUTO, ON or OFF")
set_property(CACHE MMVO_WITH_ROS PROPERTY STRINGS AUTO ON OFF)
option(MMVO_BUILD_FUZZERS "Build the libFuzzer targets tests/fuzz (clang)" OFF)
# -march=native: code for the CPU of the machine that builds (as ORB-SLAM2 builds itself). Faster
# there, but the binaries may not run on another CPU, their floating-point results can differ from
# the portable build's (wider vectors, fused multiply-adds), and a program that links this libmmvo
# must be compiled with the same flag (Eigen's alignment of the fixed-size types in the public
# headers follows the instruction set). Off by default: the portable build is the reference.
option(MMVO_NATIVE "Compile for the building machine's CPU (-march=native)" OFF)
if(MMVO_NATIVE)
  add_compile_options(-march=native)
endif()
if(MMVO_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(MMVO_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT MMVO_SANITIZE STREQUAL "")
  message(FATAL_ERROR "MMVO_SANITIZE: unknown value '${MMVO_SANITIZE}' (address, thread or empty)")
endif()
if(MMVO_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MMVO_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(NOT MMVO_BUILD_TESTS)
    message(FATAL_ERROR "MMVO_BUILD_FUZZERS needs MMVO_BUILD_TESTS (the targets live in tests/fuzz)")
  endif()
endif()

include(GNUInstallDirs)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d flann line_descriptor rgbd)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
find_package(Ceres REQUIRED)  # the local map's window bundle adjustment
find_package(nlohmann_json 3 REQUIRED)  # the JSON reports (header-only, inside the library)

# Library sources are listed per module (no globbing) in src/<module>/sources.cmake.
set(MMVO_SOURCES)
foreach(module core config io eval synth features fef2 imu estimation map reloc tracking baseline pipeline)
  include(src/${module}/sources.cmake)
endforeach()

add_library(mmvo ${MMVO_SOURCES})
if(MMVO_BUILD_FUZZERS)
  # libFuzzer's coverage feedback where the fuzz targets' input goes: the parsers (io, config, core,
  # the pipeline configuration). The rest of the library stays uninstrumented, so that the test
  # suite in the same build runs at ASan's speed, not slower still.
  set(MMVO_FUZZED_SOURCES ${MMVO_SOURCES})
  list(FILTER MMVO_FUZZED_SOURCES INCLUDE REGEX "^src/(io|config|core)/|^src/pipeline/(pipeline_config|camera_selection)")
  set_source_files_properties(${MMVO_FUZZED_SOURCES} PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()
add_library(mmvo::mmvo ALIAS mmvo)
set_target_properties(mmvo PROPERTIES OUTPUT_NAME mmvo VERSION ${PROJECT_VERSION} SOVERSION 0)
target_include_directories(mmvo
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mmvo
  PUBLIC ${OpenCV_LIBS} Eigen3::Eigen
  PRIVATE yaml-cpp spdlog::spdlog Threads::Threads Ceres::ceres
          $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)  # header-only, in .cc files only: not exported
target_include_directories(mmvo SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_options(mmvo PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)

set(MMVO_ROS_BUILT FALSE)
if(NOT MMVO_WITH_ROS STREQUAL "OFF")
  if(NOT MMVO_WITH_ROS MATCHES "^(AUTO|ON)$")
    message(FATAL_ERROR "MMVO_WITH_ROS: unknown value '${MMVO_WITH_ROS}' (AUTO, ON or OFF)")
  endif()
  include(ros/FindRos1.cmake)
  if(MMVO_ROS_FOUND)
    set(MMVO_ROS_BUILT TRUE)
    add_subdirectory(ros)
    message(STATUS "MMVO: ROS 1 adapter on (ros/: rosbag sequences, mmvo_node)")
  elseif(MMVO_WITH_ROS STREQUAL "ON")
    string(REPLACE ";" ", " _missing "${MMVO_ROS_MISSING}")
    message(FATAL_ERROR "MMVO_WITH_ROS=ON but ROS 1 is incomplete; missing: ${_missing} "
                        "(Debian 12: scripts/common.sh installs MMVO_ROS_PACKAGES)")
  else()
    message(STATUS "MMVO: ROS 1 adapter off (not found: ${MMVO_ROS_MISSING})")
  endif()
endif()

if(MMVO_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(MMVO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# --- install + package config so that find_package(mmvo) works -------------------------------
include(CMakePackageConfigHelpers)
install(TARGETS mmvo EXPORT mmvoTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/mmvo DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/mmvo/config)
install(EXPORT mmvoTargets NAMESPACE mmvo:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mmvo)
configure_package_config_file(cmake/mmvoConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/mmvoConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mmvo)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mmvoConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mmvoConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/mmvoConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mmvo)
