list(APPEND MMVO_SOURCES
  src/reloc/keyframe_database.cc
  src/reloc/place_descriptor.cc
  src/reloc/reloc_options.cc
  src/reloc/relocalise.cc)
