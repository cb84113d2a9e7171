# Fuzz targets (fuzz_targets.h): replayed over their corpora in the normal suite; with
# MMVO_BUILD_FUZZERS (clang) also one libFuzzer binary per target, fuzz_<name> (./scripts/check.sh).
add_library(mmvo_fuzz_targets STATIC fuzz_targets.cc)
target_link_libraries(mmvo_fuzz_targets PUBLIC mmvo::mmvo)
target_include_directories(mmvo_fuzz_targets PUBLIC ${PROJECT_SOURCE_DIR}/tests PRIVATE ${PROJECT_SOURCE_DIR}/src)

mmvo_add_test(fuzz corpus_replay_test.cc)
target_link_libraries(test_fuzz_corpus_replay_test PRIVATE mmvo_fuzz_targets)

if(MMVO_BUILD_FUZZERS)
  target_compile_options(mmvo_fuzz_targets PRIVATE -fsanitize=fuzzer-no-link)
  foreach(pair TumList:tum_list Trajectory:trajectory Imu:imu PipelineConfig:pipeline_config
               ConfigOverride:config_override CameraYaml:camera_yaml Png:png NanosecondNames:nanosecond_names)
    string(REPLACE ":" ";" pair ${pair})
    list(GET pair 0 function)
    list(GET pair 1 name)
    add_executable(fuzz_${name} fuzz_main.cc)
    target_compile_definitions(fuzz_${name} PRIVATE MMVO_FUZZ_FUNCTION=${function})
    target_link_libraries(fuzz_${name} PRIVATE mmvo_fuzz_targets)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  endforeach()
endif()
