# Tests of src/io (one binary per file).
mmvo_add_test(io trajectory_io_test.cc)
mmvo_add_test(io dataset_test.cc)
mmvo_add_test(io tum_dataset_test.cc)
mmvo_add_test(io indoormcd_dataset_test.cc)
mmvo_add_test(io image_file_test.cc)
mmvo_add_test(io imu_io_test.cc)
mmvo_add_test(io tum_real_data_test.cc LABELS dataset SKIPPABLE)
