# Tests of src/pipeline (one binary per file).
mmvo_add_test(pipeline pipeline_config_test.cc)
mmvo_add_test(pipeline camera_selection_test.cc)
mmvo_add_test(pipeline real_data_replay_test.cc LABELS dataset SKIPPABLE TIMEOUT 900 COST 50)
mmvo_add_test(pipeline replay_synthetic_test.cc TIMEOUT 900 COST 210)
mmvo_add_test(pipeline benchmark_test.cc)
target_include_directories(test_pipeline_benchmark_test PRIVATE ${PROJECT_SOURCE_DIR}/apps)  # looped_sequence.h
mmvo_add_test(pipeline replay_modes_test.cc LABELS synth threads COST 50)
mmvo_add_test(pipeline replay_interruption_test.cc LABELS synth threads)
mmvo_add_test(pipeline live_test.cc LABELS synth threads)
mmvo_add_test(pipeline depth_check_test.cc)
mmvo_add_test(pipeline replay_outputs_test.cc)
