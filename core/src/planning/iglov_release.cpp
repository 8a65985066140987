#include "vantage/planning/iglov_release.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vantage/planning/sampling.h"

namespace vantage {

const OptionSchema<ReleaseOptions>& ReleaseOptions::Schema() {
  using O = ReleaseOptions;
  // Bounds of the counts that size an allocation, as the paper preset's (sampling.n_ap,
  // sampling.n_sp, polynomial.degree, polynomial.best_point_max_iterations).
  constexpr int kMaxLines = 100;
  constexpr int kMaxLateralHalfCount = 500;
  constexpr int kMaxColumnVoxels = 100;
  constexpr int kMaxDegree = 30;
  constexpr int kMaxIterations = 100000;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Add({.key = "release.num_lines", .doc = "sample lines ahead (Anchor_size)", .lo = 1,
                .hi = kMaxLines},
               &O::num_lines)
          .Add({.key = "release.line_start", .unit = "m",
                .doc = "distance of the first line (Trajector_Grow_Start)", .lo = 0.0,
                .lo_open = true},
               &O::line_start)
          .Add({.key = "release.line_step", .unit = "m",
                .doc = "distance between lines (Anchor_step_size)", .lo = 0.0, .lo_open = true},
               &O::line_step)
          .Add({.key = "release.lateral_half_count",
                .doc = "samples each side of a line (Horizon_search_range)", .lo = 1,
                .hi = kMaxLateralHalfCount},
               &O::lateral_half_count)
          .Add({.key = "release.lateral_step", .unit = "m",
                .doc = "spacing of a line's samples (Octomap_Resolution_)", .lo = 0.0,
                .lo_open = true},
               &O::lateral_step)
          .Add({.key = "release.column_above", .doc = "voxels summed above a sample", .lo = 0,
                .hi = kMaxColumnVoxels},
               &O::column_above)
          .Add({.key = "release.column_below", .doc = "voxels summed below a sample", .lo = 0,
                .hi = kMaxColumnVoxels},
               &O::column_below)
          .Add({.key = "release.min_information", .doc = "S threshold of a sample", .lo = 0.0},
               &O::min_information)
          .Add({.key = "release.line_gain_sum", .doc = "per-line scaling target of Σ g",
                .lo = 0.0, .lo_open = true},
               &O::line_gain_sum)
          .Add({.key = "release.min_line_sum", .doc = "no scaling below this |Σ g|", .lo = 0.0},
               &O::min_line_sum)
          .Add({.key = "release.best_sample_penalty",
                .doc = "penalty per lateral index (0.6/Horizon_search_range)", .lo = 0.0},
               &O::best_sample_penalty)
          .Add({.key = "release.degree", .doc = "polynomial order per line (poly_order)", .lo = 1,
                .hi = kMaxDegree},
               &O::degree)
          .Add({.key = "release.w_info", .doc = "information weight (wInfo_gradient_)", .lo = 0.0},
               &O::w_info)
          .Add({.key = "release.w_smooth", .doc = "smoothness weight (wSmoothness_)", .lo = 0.0},
               &O::w_smooth)
          .Add({.key = "release.smooth_gradient", .doc = "the Eq. 25 factor (the release: 4)",
                .lo = 0.0},
               &O::smooth_gradient)
          .Add({.key = "release.iterations", .doc = "refinement iterations (max_iterator_)",
                .lo = 0, .hi = kMaxIterations},
               &O::iterations)
          .Add({.key = "release.predict_steps", .doc = "horizon positions (Predict_step)", .lo = 1,
                .hi = kMaxLines},
               &O::predict_steps)
          .Add({.key = "release.step_window", .doc = "lines per position (N_ap)", .lo = 1,
                .hi = kMaxLines},
               &O::step_window)
          .Add({.key = "release.index_clamp", .doc = "clamp of the lateral index",
                .lo = 0.0, .lo_open = true},
               &O::index_clamp)
          .Add({.key = "release.warmup_cycles", .doc = "cycles before the refinement starts",
                .lo = 0},
               &O::warmup_cycles)
          .Require({"release.degree", "release.lateral_half_count"},
                   "a degree-n fit needs n + 1 <= 2·lateral_half_count + 1 samples per line",
                   [](const O& o) { return o.degree + 1 <= 2 * o.lateral_half_count + 1; })
          .Require({"release.predict_steps", "release.step_window", "release.num_lines"},
                   "predict_steps + step_window − 1 must be <= num_lines",
                   [](const O& o) { return o.predict_steps + o.step_window - 1 <= o.num_lines; });
  return s;
}

std::vector<Eigen::Vector3d> ReleaseSamplePoints(const ReleaseOptions& o,
                                                 const Eigen::Vector3d& camera, double motion_yaw) {
  const Eigen::Vector3d d(std::cos(motion_yaw), std::sin(motion_yaw), 0.0);
  const Eigen::Vector3d n(-d.y(), d.x(), 0.0);  // Rot_90·d (view_planning.cpp:805-807)
  std::vector<Eigen::Vector3d> points;
  points.reserve(static_cast<size_t>(o.num_lines * (2 * o.lateral_half_count + 1)));
  for (int l = 0; l < o.num_lines; ++l) {
    const Eigen::Vector3d anchor = camera + d * (o.line_start + l * o.line_step);
    for (int s = 0; s <= 2 * o.lateral_half_count; ++s) {
      points.push_back(anchor + n * (ReleaseLateralIndex(o, s) * o.lateral_step));
    }
  }
  return points;
}

std::vector<double> ReleaseLineGains(const ReleaseOptions& o, std::span<const double> sums) {
  std::vector<double> g(sums.size(), 0.0);
  for (size_t s = 0; s < sums.size(); ++s) {
    const double i = std::abs(ReleaseLateralIndex(o, static_cast<int>(s)));
    if (sums[s] > o.min_information) g[s] = sums[s] * (1.0 - i / o.lateral_half_count);
  }
  return g;
}

int ReleaseBestSample(const ReleaseOptions& o, std::span<const double> gains, double* score) {
  // The release starts from 1000 and keeps the last sample with mid_val <= min.
  int best = 0;
  double best_score = std::numeric_limits<double>::infinity();
  for (size_t s = 0; s < gains.size(); ++s) {
    const double i = std::abs(ReleaseLateralIndex(o, static_cast<int>(s)));
    const double v = -gains[s] * (1.0 - o.best_sample_penalty * i);
    if (v <= best_score) {
      best_score = v;
      best = static_cast<int>(s);
    }
  }
  if (score != nullptr) *score = best_score;
  return best;
}

std::vector<double> ReleaseScaleLine(const ReleaseOptions& o, std::span<const double> gains) {
  double sum = 0.0;
  for (double g : gains) sum += g;
  std::vector<double> out(gains.begin(), gains.end());
  if (std::abs(sum) > o.min_line_sum) {
    for (double& g : out) g = g / sum * o.line_gain_sum;
  }
  return out;
}

std::vector<int> ReleaseStepLines(const ReleaseOptions& o, std::span<const double> scores) {
  std::vector<int> lines;
  for (int t = 0; t < o.predict_steps; ++t) {
    const auto first = scores.begin() + t;
    const auto last = first + std::min<std::ptrdiff_t>(o.step_window, scores.end() - first);
    lines.push_back(static_cast<int>(std::min_element(first, last) - scores.begin()));
  }
  return lines;
}

void ReleaseRefine(const ReleaseOptions& o, std::span<const Polynomial1d> lines,
                   std::span<const int> step_lines, const Eigen::Vector3d& lateral,
                   std::vector<Eigen::Vector3d>* sequence, std::vector<double>* line_index) {
  std::vector<Eigen::Vector3d>& p = *sequence;
  const int size = static_cast<int>(p.size());
  const int steps = static_cast<int>(step_lines.size());
  for (int it = 0; it < o.iterations; ++it) {
    // Smoothness, Gauss-Seidel over the interior positions (igo_planner.cpp:410-427).
    for (int k = 1; k < size - 1; ++k) {
      p[static_cast<size_t>(k)] +=
          o.w_smooth * o.smooth_gradient *
          (p[static_cast<size_t>(k - 1)] - 2.0 * p[static_cast<size_t>(k)] +
           p[static_cast<size_t>(k + 1)]);
    }
    // Information (igo_planner.cpp:429-438, info_gradient_Term :352-390).
    for (int k = 0; k < size; ++k) {
      const int t = o.off_by_one ? k : k - 1;  // the step whose line gives position k's gradient
      if (t < 0 || t >= steps) continue;
      const int line = step_lines[static_cast<size_t>(t)];
      double& c = (*line_index)[static_cast<size_t>(line)];
      const double clamped = std::clamp(c, -o.index_clamp, o.index_clamp);
      const double slope = lines[static_cast<size_t>(line)].Derivative(clamped);
      c += o.w_info * slope;
      p[static_cast<size_t>(k)] += o.w_info * o.lateral_step * slope * lateral;
    }
  }
}

}  // namespace vantage
