# Tests of src/imu (one binary per file).
mmvo_add_test(imu preintegration_test.cc)
mmvo_add_test(imu imu_stream_test.cc)
mmvo_add_test(imu inertial_estimator_test.cc LABELS synth)
mmvo_add_test(imu imu_consistency_test.cc)
