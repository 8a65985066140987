#pragma once
// Regression-accuracy evaluation (paper Sec. V-B, Fig. 8): how well the degree-n polynomial of
// Eq. 13, fitted to the gains of the samples at interval Δθ, reproduces the gain along a sample
// circle, on the map the SLAM has built at representative locations E1..E5 of a run.
//
// At a location (estimated camera position χ^wc, motion yaw ψ = yaw of the estimated base x
// axis, ground height = estimated base origin z) and circle radius r, the Eq. 12 gain
//   g(θ) = S(θ)·(1 − κ|θ|/π),  S(θ) = Σ_{v ∈ S_np(p(θ))} I(χ^wc, p_v)
// is evaluated (i) densely at θ = k·δ, |θ| ≤ A_Δθ (δ = regression.dense_step, 0.01 rad), and
// (ii) at the samples θ_j = j·Δθ, |j| ≤ ⌊A/Δθ⌋, with A = N_SP/2·Δθ_config the configured
// sampling half-range (π for Table I) and A_Δθ = ⌊A/Δθ⌋·Δθ the half-range the samples span.
// Gains of a location and radius are divided by the largest dense S (so they lie in [0, 1];
// no single argmax changes). The polynomial f is fitted to (ii) (polynomial.fit method) and
//   θ_best = dense argmax of g,  θ_poly = argmax of f on [−A_Δθ, A_Δθ] (exact: roots of f'),
//   θ_err = |wrap(θ_best − θ_poly)|,
// gain RMSE at the samples and over the dense grid, max |f − g| over the dense grid, and the
// fit time (factorisation + solve) [µs].
//
// Usage:
//   StatusOr<RegressionEvalOptions> o = ReadRegressionEvalOptions(config);
//   StatusOr<RegressionEvalResult> r = RunRegressionEval(config, /*seed=*/0);
//   WriteFileAtomically("regression.csv", RegressionRowsCsv(r->rows));

#include <Eigen/Core>
#include <numbers>
#include <string>
#include <vector>

#include "vantage/common/options.h"
#include "vantage/common/status.h"
#include "vantage/experiments/config.h"
#include "vantage/map/information_map.h"
#include "vantage/planning/gain.h"
#include "vantage/planning/polynomial.h"
#include "vantage/planning/sampling.h"

namespace vantage {

struct RegressionEvalOptions {
  std::vector<double> distances = {10, 30, 50, 70, 90};  // E1..E5 along the path [m]
  std::vector<int> degrees = {2, 4, 6, 8};
  std::vector<double> intervals_deg = {11.46, 20, 30};
  bool all_circles = false;  // false: the middle circle i = N_AP/2 only
  // Fig. 8's unstated choices (docs/evaluations.md): the circle radius (> 0: this one circle
  // instead of `all_circles`' choice [m]), the half-range A of the fitted θ interval
  // (regression.theta_range_deg; π: the sampling's whole ±N_SP/2·Δθ) and d_n (gain.d_n).
  double radius = 0.0;
  double theta_range = std::numbers::pi;  // [rad], in (0, π]
  double dense_step = 0.01;  // [rad]
  PolynomialFitMethod fit = PolynomialFitMethod::kScaledQr;
  SamplingOptions sampling;  // circles and half-range A (sampling.* keys)
  GainOptions gain;          // d_n, κ, layer (gain.* keys; normalisation as described above)
  // The scalar keys regression.*, polynomial.fit, the sampling's and gain's keys, and the rules
  // on the lists (regression.distances, degrees, intervals_deg); IsValid checks them all.
  static const OptionSchema<RegressionEvalOptions>& Schema();
  bool IsValid(std::string* error) const { return Schema().Check(*this, error); }
};

// Reads regression.*, sampling.*, gain.d_n, gain.motion_penalty, gain.layer and polynomial.fit; errors
// name the key and where it was set.
StatusOr<RegressionEvalOptions> ReadRegressionEvalOptions(const Config& config);

// Where a location is, as the SLAM estimates it.
struct RegressionLocation {
  std::string name;       // "E1"
  double distance = 0.0;  // [m] along the path
  Eigen::Vector3d camera = Eigen::Vector3d::Zero();
  double motion_yaw = 0.0;     // [rad]
  double ground_height = 0.0;  // [m]
};

struct RegressionRow {
  std::string location;
  double distance_m = 0.0, circle_radius = 0.0;
  int degree = 0;
  double interval_deg = 0.0;
  double theta_best = 0.0, theta_poly = 0.0, theta_err = 0.0;
  double gain_rmse_samples = 0.0, gain_rmse_dense = 0.0, gain_max_err_dense = 0.0;
  double fit_time_us = 0.0;
};

struct RegressionCurveRow {
  std::string location;
  int degree = 0;
  double interval_deg = 0.0;
  double theta = 0.0, gain_dense = 0.0, gain_poly = 0.0;
};

// Evaluates every circle (options.all_circles) × degree × interval at one location of `map`,
// appending to rows / curves (curves may be null). A circle whose dense gain is zero
// everywhere (no information: no argmax to compare) is an error when it is the only circle;
// of several circles, it is left out and named in `skipped` (if non-null), and only a location
// with no informative circle at all is an error. An error too if a fit fails.
Status EvaluateRegressionAt(const InformationMap& map, const RegressionLocation& location,
                            const RegressionEvalOptions& options, std::vector<RegressionRow>* rows,
                            std::vector<RegressionCurveRow>* curves,
                            std::vector<std::string>* skipped = nullptr);

struct RegressionEvalResult {
  std::vector<RegressionLocation> locations;
  std::vector<RegressionRow> rows;
  std::vector<RegressionCurveRow> curves;
  // Circles left out for lack of information ("E2: r = 2 m"), see EvaluateRegressionAt.
  std::vector<std::string> skipped_circles;
};

// Runs the closed loop of `config` (seed) and evaluates each regression.distances location on
// the map the SLAM has built when the robot first passes it. An error names regression.distances
// if the run ends (or loses tracking) before a location.
StatusOr<RegressionEvalResult> RunRegressionEval(const Config& config, std::uint64_t seed);

// CSV text with the header of the issue (see docs/evaluations.md).
std::string RegressionRowsCsv(const std::vector<RegressionRow>& rows);
std::string RegressionCurvesCsv(const std::vector<RegressionCurveRow>& curves);
// Markdown table: max θ_err over locations (and circles) per degree × interval.
std::string RegressionSummaryTable(const std::vector<RegressionRow>& rows);

}  // namespace vantage
