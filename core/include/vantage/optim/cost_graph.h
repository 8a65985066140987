#pragma once
// CostGraph: a minimisation problem as a factor graph of parameter blocks and cost terms.
//
// The variables x ∈ R^n are split into named parameter blocks (e.g. the angle, or angle and
// radius, of each future view-landing-point of the receding horizon, paper Eq. 20). The
// objective is a sum of small terms, each reading a few blocks:
//
//     f(x) = Σ_k  term_k(x_{b(k,0)}, x_{b(k,1)}, ...)
//
// (for IGLOV: unary information terms −λ_info·½F², ternary smoothness terms
// λ_smo·‖Δp_{t+1} − Δp_t‖², Eq. 21-22). Every term supplies its value and analytic gradient,
// and may supply a least-squares form Σ r_i² for trust-region solvers. Optional box bounds per
// coordinate and inequality constraints c(x) ≤ 0 (gimbal limits, max change per step) complete
// the problem. Solvers (vantage/optim/solver.h) see only this interface.
//
// Usage:
//   CostGraph g;
//   int a = g.AddParameterBlock(1, "theta_1");
//   int b = g.AddParameterBlock(1, "theta_2");
//   g.AddCostTerm(std::make_unique<MyUnary>(), {a});
//   g.AddCostTerm(std::make_unique<MyPair>(), {a, b});
//   std::vector<double> x = {0.1, 0.2}, grad(2);
//   double f;
//   if (g.Evaluate(x, &f, grad)) { ... }
//   std::cout << g.ToDot();

#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "vantage/common/status.h"

namespace vantage {

// One differentiable term of the objective (or one inequality constraint c(x) <= 0).
class CostTerm {
 public:
  // How (and whether) the term can be written as a sum of squares.
  enum class LeastSquaresForm {
    kNone,       // no residual form
    kExact,      // value == Σ r_i² exactly
    kSurrogate,  // Σ r_i² is a documented surrogate with (approximately) the same minimiser
  };

  virtual ~CostTerm() = default;

  // Short human-readable name ("info[t=3]", "smooth[2,3,4]"): used in DOT output and errors.
  virtual std::string Name() const = 0;
  // Sizes of the parameter blocks the term reads, in the order it reads them.
  virtual std::vector<int> BlockSizes() const = 0;

  // value = term(blocks). If `gradients` is non-null, gradients[k] (itself nullable) receives
  // ∂term/∂block_k (BlockSizes()[k] entries). Returns false if the term cannot be evaluated
  // at this point (the caller treats that as a failed evaluation, never as a value).
  virtual bool Evaluate(const double* const* blocks, double* value,
                        double* const* gradients) const = 0;

  virtual LeastSquaresForm least_squares_form() const { return LeastSquaresForm::kNone; }
  virtual int NumResiduals() const { return 0; }
  // residuals: NumResiduals() values. If `jacobians` is non-null, jacobians[k] (nullable) is
  // the row-major NumResiduals() x BlockSizes()[k] Jacobian of the residuals w.r.t. block k.
  virtual bool EvaluateResiduals(const double* const* /*blocks*/, double* /*residuals*/,
                                 double* const* /*jacobians*/) const {
    return false;
  }
};

class CostGraph {
 public:
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();

  struct BlockInfo {
    std::string name;
    int size = 0;
    int offset = 0;  // index of the block's first coordinate in the flattened x
  };
  struct TermEntry {
    std::unique_ptr<CostTerm> term;
    std::vector<int> blocks;  // parameter-block indices, in the order the term reads them
  };

  CostGraph() = default;
  CostGraph(CostGraph&&) = default;
  CostGraph& operator=(CostGraph&&) = default;

  // Returns the new block's index. size must be >= 1.
  int AddParameterBlock(int size, std::string name);
  // Box bounds on coordinate `coord` of `block` (defaults: -inf, +inf).
  Status SetBounds(int block, int coord, double lower, double upper);

  // Adds a term of the objective. Checks that `blocks` exist and match term->BlockSizes().
  StatusOr<int> AddCostTerm(std::unique_ptr<CostTerm> term, std::vector<int> blocks);
  // Adds an inequality constraint term(x) <= 0.
  StatusOr<int> AddConstraint(std::unique_ptr<CostTerm> term, std::vector<int> blocks);

  int num_blocks() const { return static_cast<int>(blocks_.size()); }
  int num_parameters() const { return num_parameters_; }
  const BlockInfo& block(int i) const { return blocks_[static_cast<size_t>(i)]; }
  const std::vector<TermEntry>& terms() const { return terms_; }
  const std::vector<TermEntry>& constraints() const { return constraints_; }
  // Flattened bounds, num_parameters() entries each.
  const std::vector<double>& lower_bounds() const { return lower_; }
  const std::vector<double>& upper_bounds() const { return upper_; }
  bool has_bounds() const;

  // Objective at the flattened x (num_parameters() entries). If `gradient` is non-empty it must
  // have num_parameters() entries and receives ∇f. Returns false if any term fails or the
  // result is not finite.
  bool Evaluate(std::span<const double> x, double* value, std::span<double> gradient = {}) const;
  // Value (and optionally full-length gradient) of constraint `index` at x.
  bool EvaluateConstraint(int index, std::span<const double> x, double* value,
                          std::span<double> gradient = {}) const;
  // Whether x satisfies bounds and constraints within `tolerance`.
  bool IsFeasible(std::span<const double> x, double tolerance = 1e-9) const;
  // Clamps x into the box bounds.
  void ProjectOntoBounds(std::span<double> x) const;

  // Graphviz DOT: parameter blocks as ellipses, terms as boxes, constraints as diamonds.
  std::string ToDot() const;

 private:
  StatusOr<int> AddEntry(std::vector<TermEntry>* list, std::unique_ptr<CostTerm> term,
                         std::vector<int> blocks);
  bool EvaluateEntry(const TermEntry& e, std::span<const double> x, double* value,
                     std::span<double> gradient, std::vector<double>* scratch) const;

  std::vector<BlockInfo> blocks_;
  std::vector<TermEntry> terms_;
  std::vector<TermEntry> constraints_;
  std::vector<double> lower_, upper_;
  int num_parameters_ = 0;
};

}  // namespace vantage
