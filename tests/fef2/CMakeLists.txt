# Tests of src/fef2 (one binary per file).
mmvo_add_test(fef2 iacc_test.cc)
mmvo_add_test(fef2 ircc_test.cc)
mmvo_add_test(fef2 fef2_scorer_test.cc)
mmvo_add_test(fef2 gftt_sizer_test.cc)
mmvo_add_test(fef2 line_cluster_scene_test.cc LABELS synth)
