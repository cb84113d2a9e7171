# Tests of src/core (one binary per file).
mmvo_add_test(core camera_test.cc)
mmvo_add_test(core file_paths_test.cc)
mmvo_add_test(core text_output_test.cc)
mmvo_add_test(core job_pool_test.cc)
