# Tests of src/estimation (one binary per file).
mmvo_add_test(estimation pnp_ransac_test.cc)
mmvo_add_test(estimation p3p_test.cc)
mmvo_add_test(estimation cme_residuals_test.cc)
mmvo_add_test(estimation cme_test.cc)
mmvo_add_test(estimation cme_arrangements_test.cc)
mmvo_add_test(estimation cme_options_test.cc)
mmvo_add_test(estimation rotation_prior_test.cc)
mmvo_add_test(estimation cme_point_pass_test.cc)
