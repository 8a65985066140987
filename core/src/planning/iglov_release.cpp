#include "vantage/planning/iglov_release.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vantage/planning/sampling.h"

namespace vantage {

bool ReleaseOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (num_lines < 1) return fail("release.num_lines must be >= 1");
  if (!(line_start > 0.0) || !(line_step > 0.0) || !(lateral_step > 0.0)) {
    return fail("release distances must be > 0");
  }
  if (lateral_half_count < 1) return fail("release.lateral_half_count must be >= 1");
  if (column_above < 0 || column_below < 0) return fail("release column extents must be >= 0");
  if (!(min_information >= 0.0) || !(line_gain_sum > 0.0) || !(min_line_sum >= 0.0)) {
    return fail("release gain thresholds must be >= 0 (line_gain_sum > 0)");
  }
  if (!(best_sample_penalty >= 0.0)) return fail("release.best_sample_penalty must be >= 0");
  if (degree < 1 || degree + 1 > 2 * lateral_half_count + 1) {
    return fail("release.degree must be in [1, 2·lateral_half_count]");
  }
  if (!(w_info >= 0.0) || !(w_smooth >= 0.0) || !(smooth_gradient >= 0.0)) {
    return fail("release weights must be >= 0");
  }
  if (iterations < 0 || warmup_cycles < 0) return fail("release iteration counts must be >= 0");
  if (predict_steps < 1 || step_window < 1 || predict_steps + step_window - 1 > num_lines) {
    return fail("release: predict_steps + step_window - 1 must be <= num_lines (both >= 1)");
  }
  if (!(index_clamp > 0.0)) return fail("release.index_clamp must be > 0");
  return true;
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
