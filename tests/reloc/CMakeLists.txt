# Tests of src/reloc (one binary per file).
mmvo_add_test(reloc place_descriptor_test.cc)
mmvo_add_test(reloc keyframe_database_test.cc)
mmvo_add_test(reloc relocalise_test.cc LABELS synth COST 20)
mmvo_add_test(reloc place_recall_test.cc LABELS synth COST 30)
mmvo_add_test(reloc place_recall_real_test.cc LABELS dataset SKIPPABLE COST 20)
