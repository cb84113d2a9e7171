# tests of the baseline module
mmvo_add_test(baseline rgbd_odometry_test.cc LABELS synth)
