#include "mmvo/eval/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mmvo/core/error.h"

namespace mmvo {
namespace {

const cv::Scalar kBlack(0, 0, 0), kGrid(225, 225, 225), kAxis(90, 90, 90), kGt(40, 40, 40);
const cv::Scalar kRmse(30, 30, 220), kBar(200, 140, 60), kBarEdge(130, 80, 30);
// Estimate colours per origin (BGR): blue, orange, green, purple, brown, pink.
const cv::Scalar kPalette[] = {{200, 110, 30}, {20, 130, 245}, {60, 160, 40},
                               {180, 80, 150}, {40, 80, 140},  {190, 120, 230}};
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kSmall = 0.45, kLabel = 0.55;

std::string Fmt(const char* fmt, double x) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, x);
  return buf;
}

void Text(cv::Mat& img, const std::string& s, cv::Point p, double scale = kLabel, const cv::Scalar& c = kBlack) {
  cv::putText(img, s, p, kFont, scale, c, 1, cv::LINE_AA);
}

cv::Size TextSize(const std::string& s, double scale = kLabel) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, 1, &baseline);
}

// Text centred horizontally on x, baseline at y.
void CenteredText(cv::Mat& img, const std::string& s, int x, int y, double scale = kLabel) {
  Text(img, s, {x - TextSize(s, scale).width / 2, y}, scale);
}

// Text turned 90° counter-clockwise, centred vertically on y, left edge at x.
void VerticalText(cv::Mat& img, const std::string& s, int x, int y) {
  const cv::Size size = TextSize(s);
  cv::Mat strip(size.height + 8, size.width + 4, CV_8UC3, cv::Scalar::all(255));
  Text(strip, s, {2, size.height + 2});
  cv::rotate(strip, strip, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect roi(x, y - strip.rows / 2, strip.cols, strip.rows);
  if ((roi & cv::Rect(0, 0, img.cols, img.rows)) == roi) strip.copyTo(img(roi));
}

// 1, 2 or 5 times a power of ten, about range / 5.
double NiceStep(double range) {
  const double raw = std::max(range, 1e-9) / 5.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / p;
  return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}

std::string TickFormat(double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  return "%." + std::to_string(decimals) + "f";
}

// Maps data coordinates of one panel to pixels.
struct Axes {
  cv::Rect area;
  double u0 = 0, u1 = 1, v0 = 0, v1 = 1;  // data range shown
  cv::Point ToPx(double u, double v) const {
    return {area.x + static_cast<int>(std::lround((u - u0) / (u1 - u0) * area.width)),
            area.y + area.height - static_cast<int>(std::lround((v - v0) / (v1 - v0) * area.height))};
  }
};

// Grid, frame, ticks with labels and axis titles.
void DrawAxes(cv::Mat& img, const Axes& ax, const std::string& u_label, const std::string& v_label) {
  const double su = NiceStep(ax.u1 - ax.u0), sv = NiceStep(ax.v1 - ax.v0);
  const std::string fu = TickFormat(su), fv = TickFormat(sv);
  for (double u = std::ceil(ax.u0 / su) * su; u <= ax.u1 + 1e-9 * su; u += su) {
    const cv::Point p = ax.ToPx(u, ax.v0);
    cv::line(img, {p.x, ax.area.y}, p, kGrid, 1);
    cv::line(img, p, {p.x, p.y + 5}, kAxis, 1);
    CenteredText(img, Fmt(fu.c_str(), std::abs(u) < 1e-9 * su ? 0.0 : u), p.x, p.y + 20, kSmall);
  }
  for (double v = std::ceil(ax.v0 / sv) * sv; v <= ax.v1 + 1e-9 * sv; v += sv) {
    const cv::Point p = ax.ToPx(ax.u0, v);
    cv::line(img, p, {ax.area.x + ax.area.width, p.y}, kGrid, 1);
    cv::line(img, {p.x - 5, p.y}, p, kAxis, 1);
    const std::string s = Fmt(fv.c_str(), std::abs(v) < 1e-9 * sv ? 0.0 : v);
    Text(img, s, {p.x - 8 - TextSize(s, kSmall).width, p.y + 5}, kSmall);
  }
  cv::rectangle(img, ax.area, kAxis, 1);
  CenteredText(img, u_label, ax.area.x + ax.area.width / 2, ax.area.y + ax.area.height + 45);
  VerticalText(img, v_label, ax.area.x - 68, ax.area.y + ax.area.height / 2);
}

void DrawLegend(cv::Mat& img, const cv::Rect& area, const std::vector<std::pair<std::string, cv::Scalar>>& entries) {
  int width = 0;
  for (const auto& e : entries) width = std::max(width, TextSize(e.first, kSmall).width);
  const cv::Rect box(area.x + 10, area.y + 10, width + 50, 20 * static_cast<int>(entries.size()) + 8);
  cv::rectangle(img, box, cv::Scalar::all(255), cv::FILLED);
  cv::rectangle(img, box, kAxis, 1);
  for (size_t k = 0; k < entries.size(); ++k) {
    const int y = box.y + 16 + 20 * static_cast<int>(k);
    cv::line(img, {box.x + 8, y - 4}, {box.x + 32, y - 4}, entries[k].second, 2, cv::LINE_AA);
    Text(img, entries[k].first, {box.x + 40, y}, kSmall);
  }
}

void DrawTopView(cv::Mat& img, const cv::Rect& panel, const EvaluationResult& r) {
  const char* names[] = {"x", "y", "z"};
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& p : r.gt_positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // The two axes along which ground truth extends most, kept in x, y, z order.
  int drop = 0;
  const Vec3 extent = hi - lo;
  extent.minCoeff(&drop);
  const int a = drop == 0 ? 1 : 0, b = drop == 2 ? 1 : 2;
  double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
  for (const auto* list : {&r.gt_positions, &r.aligned_est_positions}) {
    for (const Vec3& p : *list) {
      u0 = std::min(u0, p[a]), u1 = std::max(u1, p[a]);
      v0 = std::min(v0, p[b]), v1 = std::max(v1, p[b]);
    }
  }
  Axes ax;
  ax.area = cv::Rect(panel.x + 85, panel.y + 40, panel.width - 105, panel.height - 105);
  // Equal scale: the same metres per pixel on both axes, data centred, 6 % margin.
  const double span = std::max({(u1 - u0) / ax.area.width, (v1 - v0) / ax.area.height, 1e-6}) * 1.12;
  const double uc = 0.5 * (u0 + u1), vc = 0.5 * (v0 + v1);
  ax.u0 = uc - 0.5 * span * ax.area.width, ax.u1 = uc + 0.5 * span * ax.area.width;
  ax.v0 = vc - 0.5 * span * ax.area.height, ax.v1 = vc + 0.5 * span * ax.area.height;
  DrawAxes(img, ax, std::string(names[a]) + " [m]", std::string(names[b]) + " [m]");

  std::vector<cv::Point> gt;
  for (const Vec3& p : r.gt_positions) gt.push_back(ax.ToPx(p[a], p[b]));
  cv::polylines(img, gt, false, kGt, 2, cv::LINE_AA);
  std::vector<std::vector<cv::Point>> est(r.origins.size());
  for (size_t k = 0; k < r.aligned_est_positions.size(); ++k) {
    est[r.origin_index[k]].push_back(ax.ToPx(r.aligned_est_positions[k][a], r.aligned_est_positions[k][b]));
  }
  std::vector<std::pair<std::string, cv::Scalar>> legend{{"ground truth", kGt}};
  const size_t palette = sizeof(kPalette) / sizeof(kPalette[0]);
  for (size_t o = 0; o < est.size(); ++o) {
    if (est[o].empty()) continue;
    const cv::Scalar& color = kPalette[o % palette];
    cv::polylines(img, est[o], false, color, 1, cv::LINE_AA);
    if (legend.size() <= palette) {
      std::string name = "estimate (" + r.options.alignment + "-aligned)";
      if (r.origins.size() > 1) name = "estimate, origin " + std::to_string(r.origins[o].origin_id);
      legend.emplace_back(name, color);
    }
  }
  DrawLegend(img, ax.area, legend);
  CenteredText(img, "Top view " + std::string(names[a]) + "-" + names[b] + ", ATE rmse " + Fmt("%.4f m", r.ate_m.rmse),
               ax.area.x + ax.area.width / 2, panel.y + 25, 0.6);
}

void DrawHistogram(cv::Mat& img, const cv::Rect& panel, const EvaluationResult& r, int bins) {
  bins = std::max(bins, 1);
  double max_error = 0.0;
  for (const RpePair& p : r.rpe.pairs) max_error = std::max(max_error, p.trans_error_m);
  const double top = std::max(max_error, r.rpe.trans_m.rmse) * 1.05;
  const double width = top > 0.0 ? top / bins : 1e-3 / bins;
  std::vector<int> counts(bins, 0);
  for (const RpePair& p : r.rpe.pairs) ++counts[std::min(bins - 1, static_cast<int>(p.trans_error_m / width))];
  const int max_count = std::max(1, *std::max_element(counts.begin(), counts.end()));

  Axes ax;
  ax.area = cv::Rect(panel.x + 85, panel.y + 40, panel.width - 105, panel.height - 105);
  ax.u0 = 0.0, ax.u1 = width * bins;
  ax.v0 = 0.0, ax.v1 = max_count * 1.1;
  const RpeDelta delta = ParseRpeDelta(r.options.rpe_delta);
  const std::string unit = delta.in_seconds && delta.value == 1.0 ? "m/s" : "m per " + delta.ToString();
  DrawAxes(img, ax, "RPE translational error [" + unit + "]", "pairs");
  for (int k = 0; k < bins; ++k) {
    if (counts[k] == 0) continue;
    const cv::Rect bar(ax.ToPx(k * width, counts[k]), ax.ToPx((k + 1) * width, 0.0));
    cv::rectangle(img, bar, kBar, cv::FILLED);
    cv::rectangle(img, bar, kBarEdge, 1);
  }
  const cv::Point r0 = ax.ToPx(r.rpe.trans_m.rmse, 0.0), r1 = ax.ToPx(r.rpe.trans_m.rmse, ax.v1);
  cv::line(img, r0, r1, kRmse, 2, cv::LINE_AA);
  const std::string label = "RMSE " + Fmt("%.4f ", r.rpe.trans_m.rmse) + unit;
  const int lx = r0.x + 6 + TextSize(label, kSmall).width < ax.area.x + ax.area.width
                     ? r0.x + 6
                     : r0.x - 6 - TextSize(label, kSmall).width;
  Text(img, label, {lx, ax.area.y + 18}, kSmall, kRmse);
  CenteredText(img,
               "RPE " + r.options.rpe_delta + " (" + r.options.rpe_convention + "), " +
                   std::to_string(r.rpe.pairs.size()) + " pairs",
               ax.area.x + ax.area.width / 2, panel.y + 25, 0.6);
}

}  // namespace

cv::Mat RenderEvaluationPlot(const EvaluationResult& result, const PlotOptions& options) {
  if (options.width_px < 400 || options.height_px < 300) {
    throw InvalidInput("plot size must be at least 400x300 px, got " + std::to_string(options.width_px) + "x" +
                       std::to_string(options.height_px));
  }
  cv::Mat img(options.height_px, options.width_px, CV_8UC3, cv::Scalar::all(255));
  const int title_h = options.title.empty() ? 0 : 30;
  if (title_h > 0) CenteredText(img, options.title, img.cols / 2, 22, 0.65);
  const int half = img.cols / 2;
  DrawTopView(img, cv::Rect(0, title_h, half, img.rows - title_h), result);
  DrawHistogram(img, cv::Rect(half, title_h, img.cols - half, img.rows - title_h), result, options.histogram_bins);
  return img;
}

void WriteEvaluationPlot(const std::string& path, const EvaluationResult& result, const PlotOptions& options) {
  const cv::Mat img = RenderEvaluationPlot(result, options);
  bool ok = false;
  try {
    ok = cv::imwrite(path, img);
  } catch (const cv::Exception& e) {
    throw IoError(path, 0, std::string("cannot write plot: ") + e.what());
  }
  if (!ok) throw IoError(path, 0, "cannot write plot (is the folder there and the name a .png?)");
}

}  // namespace mmvo
