list(APPEND MMVO_SOURCES
  src/fef2/fef2_options.cc
  src/fef2/fef2_scorer.cc
  src/fef2/gftt_sizer.cc
  src/fef2/iacc.cc
  src/fef2/ircc.cc)
