list(APPEND MMVO_SOURCES
  src/map/ba_problem.cc
  src/map/ba_residuals.cc
  src/map/ba_solver_ceres.cc
  src/map/ba_solver_schur.cc
  src/map/local_map.cc
  src/map/local_map_insert.cc
  src/map/local_mapper.cc
  src/map/map_options.cc
  src/map/map_tracking.cc
  src/map/projection_search.cc
  src/map/window_ba.cc)
