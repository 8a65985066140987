#include "vantage/planning/polynomial.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace vantage {
namespace {

// Relative size below which a leading coefficient is treated as zero when forming the
// companion matrix (keeps the eigenvalue problem well posed for degenerate fits).
constexpr double kLeadingCoefficientTolerance = 1e-12;
// |Im λ| / (1 + |λ|) below which an eigenvalue of the companion matrix is a real root.
constexpr double kRealRootTolerance = 1e-8;
// Backtracking factor and growth factor of the gradient-ascent step.
constexpr double kStepShrink = 0.5;
constexpr double kStepGrow = 2.0;

}  // namespace

const OptionSchema<PolynomialFitOptions>& PolynomialFitOptions::Schema() {
  using O = PolynomialFitOptions;
  // The paper compares n = 2..8; 30 bounds the Vandermonde system a value can ask for.
  constexpr int kMaxDegree = 30;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Add({.key = "polynomial.degree", .doc = "polynomial degree n per circle (Table I)",
                .lo = 1, .hi = kMaxDegree},
               &O::degree)
          .Add({.key = "polynomial.fit",
                .doc = "qr (scaled Vandermonde, stable) or normal (Eq. 16 as written)"},
               &O::method);
  return s;
}

const OptionSchema<BestPointOptions>& BestPointOptions::Schema() {
  using O = BestPointOptions;
  // Gradient-ascent iterations a value can ask for per circle.
  constexpr int kMaxBestPointIterations = 100000;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Add({.key = "polynomial.best_point",
                .doc = "gradient (the paper: ascent from the best sample) or exact roots"},
               &O::method)
          .Add({.key = "polynomial.best_point_window", .unit = "Δθ",
                .doc = "search ± this many sample spacings around each circle's best sample",
                .lo = 0.0, .infinity_ok = true},
               &O::search_half_width)
          .Add({.key = "polynomial.best_circle",
                .doc = "circle of the largest fitted value (the paper) or of the best sample"},
               &O::circle)
          .Add({.key = "polynomial.best_point_initial_step", .unit = "rad",
                .doc = "gradient ascent: first trial step (doubles on success, halves on failure)",
                .lo = 0.0, .lo_open = true},
               &O::initial_step)
          .Add({.key = "polynomial.best_point_max_iterations",
                .doc = "gradient ascent: iterations per circle", .lo = 0,
                .hi = kMaxBestPointIterations},
               &O::max_iterations)
          .Add({.key = "polynomial.best_point_step_tolerance", .unit = "rad",
                .doc = "gradient ascent: stop when the accepted step is shorter", .lo = 0.0,
                .lo_open = true},
               &O::step_tolerance);
  return s;
}

Polynomial1d::Polynomial1d(std::vector<double> coefficients, double center, double scale)
    : coefficients_(std::move(coefficients)), center_(center), scale_(scale) {
  if (coefficients_.empty()) coefficients_.push_back(0.0);
}

struct PolynomialFitter::Factorization {
  PolynomialFitMethod method = PolynomialFitMethod::kScaledQr;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr;
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
  Eigen::MatrixXd vandermonde_transpose;  // normal equations: Θᵀ
};

PolynomialFitter::PolynomialFitter() = default;
PolynomialFitter::PolynomialFitter(PolynomialFitter&&) noexcept = default;
PolynomialFitter& PolynomialFitter::operator=(PolynomialFitter&&) noexcept = default;
PolynomialFitter::~PolynomialFitter() = default;

StatusOr<PolynomialFitter> PolynomialFitter::Create(std::span<const double> theta,
                                                    const PolynomialFitOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  const int n = options.degree;
  const auto m = static_cast<Eigen::Index>(theta.size());
  if (m < n + 1) {
    return Status::InvalidArgument("polynomial fit of degree " + std::to_string(n) +
                                   " needs >= " + std::to_string(n + 1) + " samples (got " +
                                   std::to_string(m) + ")");
  }
  for (Eigen::Index j = 0; j < m; ++j) {
    if (!std::isfinite(theta[static_cast<size_t>(j)])) {
      return Status::InvalidArgument("polynomial fit: non-finite abscissa " + std::to_string(j));
    }
  }
  PolynomialFitter fitter;
  fitter.f_ = std::make_unique<Factorization>();
  fitter.f_->method = options.method;
  fitter.num_samples_ = theta.size();
  const auto [lo_it, hi_it] = std::minmax_element(theta.begin(), theta.end());
  if (options.method == PolynomialFitMethod::kScaledQr) {
    fitter.center_ = 0.5 * (*lo_it + *hi_it);
    fitter.scale_ = 0.5 * (*hi_it - *lo_it);
    if (!(fitter.scale_ > 0.0)) {
      if (n > 0) return Status::InvalidArgument("polynomial fit: all abscissae are equal");
      fitter.scale_ = 1.0;
    }
  }
  Eigen::MatrixXd vandermonde(m, n + 1);
  for (Eigen::Index j = 0; j < m; ++j) {
    const double u = (theta[static_cast<size_t>(j)] - fitter.center_) / fitter.scale_;
    double power = 1.0;
    for (int k = 0; k <= n; ++k) {
      vandermonde(j, k) = power;
      power *= u;
    }
  }
  if (options.method == PolynomialFitMethod::kScaledQr) {
    fitter.f_->qr.compute(vandermonde);
    if (fitter.f_->qr.rank() < n + 1) {
      return Status::NumericalFailure("polynomial fit: Vandermonde matrix has rank " +
                                      std::to_string(fitter.f_->qr.rank()) + " < " +
                                      std::to_string(n + 1) + " (too few distinct angles)");
    }
  } else {
    fitter.f_->vandermonde_transpose = vandermonde.transpose();
    fitter.f_->ldlt.compute(fitter.f_->vandermonde_transpose * vandermonde);
    if (fitter.f_->ldlt.info() != Eigen::Success || !fitter.f_->ldlt.isPositive()) {
      return Status::NumericalFailure("polynomial fit: normal equations are not positive definite");
    }
  }
  return fitter;
}

StatusOr<Polynomial1d> PolynomialFitter::Fit(std::span<const double> values) const {
  if (values.size() != num_samples_) {
    return Status::InvalidArgument("polynomial fit: " + std::to_string(num_samples_) +
                                   " abscissae but " + std::to_string(values.size()) + " values");
  }
  Eigen::VectorXd rhs(static_cast<Eigen::Index>(values.size()));
  for (size_t j = 0; j < values.size(); ++j) {
    if (!std::isfinite(values[j])) {
      return Status::InvalidArgument("polynomial fit: non-finite sample " + std::to_string(j));
    }
    rhs(static_cast<Eigen::Index>(j)) = values[j];
  }
  const Eigen::VectorXd coeffs =
      f_->method == PolynomialFitMethod::kScaledQr
          ? Eigen::VectorXd(f_->qr.solve(rhs))
          : Eigen::VectorXd(f_->ldlt.solve(f_->vandermonde_transpose * rhs));
  if (!coeffs.allFinite())
    return Status::NumericalFailure("polynomial fit: non-finite coefficients");
  return Polynomial1d(std::vector<double>(coeffs.data(), coeffs.data() + coeffs.size()), center_,
                      scale_);
}

StatusOr<Polynomial1d> Polynomial1d::Fit(std::span<const double> theta,
                                         std::span<const double> values,
                                         const PolynomialFitOptions& options) {
  if (theta.size() != values.size()) {
    return Status::InvalidArgument("polynomial fit: " + std::to_string(theta.size()) +
                                   " abscissae but " + std::to_string(values.size()) + " values");
  }
  auto fitter = PolynomialFitter::Create(theta, options);
  if (!fitter.ok()) return fitter.status();
  return fitter->Fit(values);
}

double Polynomial1d::ValueAndDerivative(double theta, double* derivative) const {
  const double u = (theta - center_) / scale_;
  double value = 0.0;
  double du = 0.0;
  for (auto it = coefficients_.rbegin(); it != coefficients_.rend(); ++it) {
    du = du * u + value;
    value = value * u + *it;
  }
  if (derivative != nullptr) *derivative = du / scale_;
  return value;
}

double Polynomial1d::Value(double theta) const {
  return ValueAndDerivative(theta, nullptr);
}

double Polynomial1d::Derivative(double theta) const {
  double d = 0.0;
  ValueAndDerivative(theta, &d);
  return d;
}

std::vector<double> CriticalPoints(const Polynomial1d& f, double lower, double upper) {
  // Derivative in u: d_k = (k+1) c_{k+1}, k = 0..n-1.
  const std::vector<double>& c = f.coefficients();
  std::vector<double> d;
  for (size_t k = 1; k < c.size(); ++k) d.push_back(static_cast<double>(k) * c[k]);
  double max_abs = 0.0;
  for (double v : d) max_abs = std::max(max_abs, std::abs(v));
  while (!d.empty() && std::abs(d.back()) <= kLeadingCoefficientTolerance * max_abs) d.pop_back();
  std::vector<double> roots;
  if (d.size() < 2) return roots;  // constant (or zero) derivative: no isolated critical point
  const auto deg = static_cast<Eigen::Index>(d.size()) - 1;
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(deg, deg);
  for (Eigen::Index i = 1; i < deg; ++i) companion(i, i - 1) = 1.0;
  for (Eigen::Index i = 0; i < deg; ++i) {
    companion(i, deg - 1) = -d[static_cast<size_t>(i)] / d.back();
  }
  Eigen::EigenSolver<Eigen::MatrixXd> eig(companion, /*computeEigenvectors=*/false);
  if (eig.info() != Eigen::Success) return roots;
  for (Eigen::Index i = 0; i < deg; ++i) {
    const std::complex<double> z = eig.eigenvalues()(i);
    if (std::abs(z.imag()) > kRealRootTolerance * (1.0 + std::abs(z))) continue;
    const double theta = f.center() + f.scale() * z.real();
    if (theta >= lower && theta <= upper) roots.push_back(theta);
  }
  std::sort(roots.begin(), roots.end());
  return roots;
}

namespace {

BestPoint GradientAscent(const Polynomial1d& f, double lower, double upper, double start,
                         const BestPointOptions& options) {
  double theta = std::clamp(start, lower, upper);
  double slope = 0.0;
  double value = f.ValueAndDerivative(theta, &slope);
  double step_scale = slope != 0.0 ? options.initial_step / std::abs(slope) : 0.0;
  for (int it = 0; it < options.max_iterations && slope != 0.0; ++it) {
    const double trial = std::clamp(theta + step_scale * slope, lower, upper);
    if (std::abs(trial - theta) < options.step_tolerance) break;
    double trial_slope = 0.0;
    const double trial_value = f.ValueAndDerivative(trial, &trial_slope);
    if (trial_value > value) {
      theta = trial;
      value = trial_value;
      slope = trial_slope;
      step_scale *= kStepGrow;
    } else {
      step_scale *= kStepShrink;
    }
  }
  return {theta, value};
}

}  // namespace

BestPoint MaximizeOnInterval(const Polynomial1d& f, double lower, double upper, double start,
                             const BestPointOptions& options) {
  if (lower > upper) std::swap(lower, upper);
  if (options.method == BestPointMethod::kGradientAscent) {
    return GradientAscent(f, lower, upper, start, options);
  }
  BestPoint best{lower, f.Value(lower)};
  auto consider = [&](double theta) {
    const double v = f.Value(theta);
    if (v > best.value) best = {theta, v};
  };
  consider(upper);
  for (double r : CriticalPoints(f, lower, upper)) consider(r);
  return best;
}

}  // namespace vantage
