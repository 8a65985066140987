#pragma once
// Continuous information gain along one sample circle (paper Sec. IV-C, Eq. 13-19).
//
// Eq. 13: f_i^g(ϑ) = a_0 + a_1 ϑ + ... + a_n ϑⁿ, fitted by least squares to the gains
// G_i = (g_{i,0}..g_{i,N_SP}) of the samples at angles θ_{i,j}: Θ_i A_i ≈ G_i with the
// Vandermonde matrix Θ_i (Eq. 14-15). The paper solves the normal equations
// A_i = (Θᵀ Θ)⁻¹ Θᵀ G (Eq. 16); their condition number is cond(Θ)², which for n = 6 and 19
// samples on θ ∈ [−π, π] is 1.33e6 (measured in tests/planning/polynomial_test.cpp). The
// default method is numerically stable instead:
//   kScaledQr:        u = (θ − m)/s maps the sample interval onto [−1, 1]; the Vandermonde
//                     matrix in u is solved by column-pivoting Householder QR.
//   kNormalEquations: the paper's Eq. 16 in raw θ (Cholesky/LDLT of ΘᵀΘ), for comparison.
// Either way the result is stored as coefficients c_k in u = (θ − m)/s (m = 0, s = 1 for the
// normal equations), evaluated by Horner's rule, and ∂f/∂θ = (1/s)·Σ k c_k u^{k−1} (Eq. 24).
//
// Best point (Eq. 17): ϑ_i^b = argmax f_i^g on the sampled interval [θ_min, θ_max]:
//   kGradientAscent (paper): projected gradient ascent with backtracking started from the best
//                     sample (a local maximum near it).
//   kExactRoots:      all real roots of f' in the interval (eigenvalues of the companion matrix
//                     of f' in u) plus both endpoints, the best of them (the global maximum).
//
// Usage:
//   auto f = vantage::Polynomial1d::Fit(thetas, gains, {});   // degree 6, scaled QR
//   if (!f.ok()) return f.status();
//   using std::numbers::pi;
//   vantage::BestPoint b = vantage::MaximizeOnInterval(*f, -pi, pi, best_sample_theta, {});

#include <array>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "vantage/common/enum_names.h"
#include "vantage/common/status.h"
#include "vantage/common/options.h"

namespace vantage {

enum class PolynomialFitMethod { kScaledQr, kNormalEquations };
constexpr std::array<EnumName<PolynomialFitMethod>, 2> EnumNames(PolynomialFitMethod) {
  return {
      {{PolynomialFitMethod::kScaledQr, "qr"}, {PolynomialFitMethod::kNormalEquations, "normal"}}};
}

struct PolynomialFitOptions {
  // Degree n (Table I: 6). Needs at least n + 1 samples.
  int degree = 6;
  PolynomialFitMethod method = PolynomialFitMethod::kScaledQr;
  // The keys polynomial.degree, polynomial.fit; IsValid checks the same declarations.
  static const OptionSchema<PolynomialFitOptions>& Schema();
  bool IsValid(std::string* error) const { return Schema().Check(*this, error); }
};

class Polynomial1d {
 public:
  // f(θ) = Σ_k coefficients[k]·((θ − center)/scale)^k. scale must be > 0.
  Polynomial1d(std::vector<double> coefficients, double center = 0.0, double scale = 1.0);

  // Least-squares fit of values(theta). Fails for fewer than degree + 1 distinct abscissae,
  // non-finite input or a (numerically) rank-deficient system.
  static StatusOr<Polynomial1d> Fit(std::span<const double> theta, std::span<const double> values,
                                    const PolynomialFitOptions& options);

  double Value(double theta) const;
  double Derivative(double theta) const;
  // Both at once (one Horner pass).
  double ValueAndDerivative(double theta, double* derivative) const;

  int degree() const { return static_cast<int>(coefficients_.size()) - 1; }
  const std::vector<double>& coefficients() const { return coefficients_; }
  double center() const { return center_; }
  double scale() const { return scale_; }

 private:
  std::vector<double> coefficients_;
  double center_;
  double scale_;
};

// Least-squares fitter for a FIXED set of abscissae (every circle of every horizon step shares
// the angles θ_j): the QR (or normal-equation) factorisation is computed once and each Fit()
// is a solve. Polynomial1d::Fit(theta, values) == Create(theta)->Fit(values).
class PolynomialFitter {
 public:
  static StatusOr<PolynomialFitter> Create(std::span<const double> theta,
                                           const PolynomialFitOptions& options);
  StatusOr<Polynomial1d> Fit(std::span<const double> values) const;
  std::size_t num_samples() const { return num_samples_; }

  PolynomialFitter(PolynomialFitter&&) noexcept;
  PolynomialFitter& operator=(PolynomialFitter&&) noexcept;
  ~PolynomialFitter();

 private:
  struct Factorization;
  PolynomialFitter();
  std::unique_ptr<Factorization> f_;
  std::size_t num_samples_ = 0;
  double center_ = 0.0, scale_ = 1.0;
};

enum class BestPointMethod { kGradientAscent, kExactRoots };
constexpr std::array<EnumName<BestPointMethod>, 2> EnumNames(BestPointMethod) {
  return {
      {{BestPointMethod::kGradientAscent, "gradient"}, {BestPointMethod::kExactRoots, "exact"}}};
}

struct BestPointOptions {
  BestPointMethod method = BestPointMethod::kGradientAscent;  // the paper's
  // Gradient ascent: the first trial step moves `initial_step` [rad] along the gradient; the
  // step doubles after an accepted and halves after a rejected trial.
  double initial_step = 0.05;
  int max_iterations = 100;
  // Stop when the accepted step is shorter than this [rad].
  double step_tolerance = 1e-9;
  // Half-width of the search interval around the circle's best sample, in sample spacings Δθ:
  // the best point is sought in [θ_j − w·Δθ, θ_j + w·Δθ] ∩ [−θ_max, θ_max]. A degree-6 least-
  // squares fit over [−π, π] resolves ~1 rad: it flattens the sharp motion-direction peak of
  // g = S(1 − κ|θ|/π) and moves its maximum 0.2-0.6 rad toward the side with more mass (see
  // tests/planning/iglov_consistency_test.cpp). w = 1 keeps the polynomial a refinement between
  // the best sample's neighbours; +inf (default) searches the whole interval (the paper).
  // With a finite w the horizon variables of a step are bounded to its best circle's window.
  double search_half_width = std::numeric_limits<double>::infinity();
  // How the best circle (Eq. 19) is chosen: the largest polynomial value at the circles' best
  // points (the paper), or the circle of the best sample (a smooth fit underestimates a sharp
  // peak and prefers circles with broad, lower gains; ties: the larger polynomial value).
  enum class Circle { kPolynomialValue, kBestSample };
  Circle circle = Circle::kPolynomialValue;
  // The keys polynomial.best_point*, polynomial.best_circle; IsValid checks the same
  // declarations.
  static const OptionSchema<BestPointOptions>& Schema();
  bool IsValid(std::string* error) const { return Schema().Check(*this, error); }
};
constexpr std::array<EnumName<BestPointOptions::Circle>, 2> EnumNames(BestPointOptions::Circle) {
  return {{{BestPointOptions::Circle::kPolynomialValue, "polynomial"},
           {BestPointOptions::Circle::kBestSample, "sample"}}};
}

struct BestPoint {
  double theta = 0.0;
  double value = 0.0;
};

// argmax of f on [lower, upper]; `start` (clamped into the interval) seeds gradient ascent.
BestPoint MaximizeOnInterval(const Polynomial1d& f, double lower, double upper, double start,
                             const BestPointOptions& options);

// Real roots of the derivative of f inside [lower, upper] (companion-matrix eigenvalues),
// sorted ascending. Exposed for tests.
std::vector<double> CriticalPoints(const Polynomial1d& f, double lower, double upper);

}  // namespace vantage
