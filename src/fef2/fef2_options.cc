#include "mmvo/fef2/fef2_options.h"

#include <string>

#include "mmvo/core/error.h"
#include "mmvo/core/options.h"

namespace mmvo {

void Fef2Options::Visit(OptionVisitor& v) {
  v.Field("grid_cols", &grid_cols, "IACC scoring grid columns", Range::Closed(1, 1000));
  v.Field("grid_rows", &grid_rows, "IACC scoring grid rows", Range::Closed(1, 1000));
  v.Field("weight_orb", &weight_orb, "detector weight of oFAST", Range::NonNegative());
  v.Field("weight_censure", &weight_censure, "detector weight of CenSurE", Range::NonNegative());
  v.Field("weight_gftt", &weight_gftt, "detector weight of GFTT", Range::NonNegative());
  v.Field("size_min_orb", &size_min_orb, "oFAST features needed for a GFTT size estimate", Range::AtLeast(1));
  v.Field("size_default_px", &size_default_px, "GFTT size without any oFAST reference [px]", Range::Positive());
  v.Field("approximate_gftt_sizes", &approximate_gftt_sizes, "GFTT size (descriptor patch) from oFAST sizes");
  v.Field("map_fallback_sizes", &map_fallback_sizes, "GFTT features with fallback sizes become keyframe points");
  v.Field("use_line_clusters", &use_line_clusters, "inter-class collaboration with LSD clusters");
  v.Field("baseline_drop_shortest", &baseline_drop_shortest, "share of shortest segments that are no baselines",
          Range{0.0, 1.0, false});
  v.Field("cluster_width_factor", &cluster_width_factor, "cluster width / segment width", Range::Positive());
  v.Field("cluster_match_share", &cluster_match_share, "member share for cluster correspondence",
          Range{0.0, 1.0, false});
  v.Field("outside_cluster_score", &outside_cluster_score, "S_IRCC of features outside every cluster");
  v.Field("rank_by", &rank_by, "whose S_f ranks a match", {"target", "source"});
  v.Field("keep_share", &keep_share, "share of best-scored matches handed to motion estimation", Range{0.0, 1.0, true});
  v.Field("selection", &selection, "best share as the PnP input or as its sampling set", {"subset", "sampling"});
  v.Field("keep_min", &keep_min, "minimum matches handed to motion estimation", Range::AtLeast(0));
}

void Fef2Options::Validate() const {
  Fef2Options copy = *this;
  CheckRanges(VisitOf(&copy), "tracker.scoring.fef2");
}

void Fef2Options::ValidateFor(int image_width_px, int image_height_px) const {
  Validate();
  // A cell narrower than a pixel would leave cells that can never hold a feature.
  if (grid_cols > image_width_px) {
    throw ConfigError("tracker.scoring.fef2.grid_cols: " + std::to_string(grid_cols) +
                      " columns exceed the image width " + std::to_string(image_width_px) + " px");
  }
  if (grid_rows > image_height_px) {
    throw ConfigError("tracker.scoring.fef2.grid_rows: " + std::to_string(grid_rows) +
                      " rows exceed the image height " + std::to_string(image_height_px) + " px");
  }
}

}  // namespace mmvo
