# Tests of src/tracking (one binary per file).
mmvo_add_test(tracking keyframe_selector_test.cc)
mmvo_add_test(tracking motion_model_test.cc)
mmvo_add_test(tracking tracker_test.cc LABELS synth COST 160)
mmvo_add_test(tracking keyframe_test.cc)
mmvo_add_test(tracking budget_controller_test.cc)
mmvo_add_test(tracking budget_test.cc LABELS synth COST 40)
mmvo_add_test(tracking rolling_shutter_test.cc LABELS synth COST 40)
mmvo_add_test(tracking keyframe_history_test.cc)
