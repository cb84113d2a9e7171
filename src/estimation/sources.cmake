list(APPEND MMVO_SOURCES
  src/estimation/cme.cc
  src/estimation/cme_options.cc
  src/estimation/cme_point_pass.cc
  src/estimation/cme_residuals.cc
  src/estimation/p3p.cc
  src/estimation/pnp_ransac.cc
  src/estimation/rotation_prior.cc)
