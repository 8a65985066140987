#include "vantage/optim/cost_graph.h"

#include <gtest/gtest.h>

#include <cmath>

#include "vantage/optim/solver.h"

namespace vantage {
namespace {

// f(a, b) = (a0 - 2 b0)^2 + sin(a1) * b0
class Pair final : public CostTerm {
 public:
  std::string Name() const override { return "pair"; }
  std::vector<int> BlockSizes() const override { return {2, 1}; }
  bool Evaluate(const double* const* p, double* v, double* const* g) const override {
    const double* a = p[0];
    const double* b = p[1];
    *v = std::pow(a[0] - 2.0 * b[0], 2) + std::sin(a[1]) * b[0];
    if (g != nullptr) {
      if (g[0] != nullptr) {
        g[0][0] = 2.0 * (a[0] - 2.0 * b[0]);
        g[0][1] = std::cos(a[1]) * b[0];
      }
      if (g[1] != nullptr) g[1][0] = -4.0 * (a[0] - 2.0 * b[0]) + std::sin(a[1]);
    }
    return true;
  }
};

class Unary final : public CostTerm {
 public:
  explicit Unary(double c) : c_(c) {}
  std::string Name() const override { return "unary"; }
  std::vector<int> BlockSizes() const override { return {1}; }
  bool Evaluate(const double* const* p, double* v, double* const* g) const override {
    *v = std::exp(c_ * p[0][0]);
    if (g != nullptr && g[0] != nullptr) g[0][0] = c_ * std::exp(c_ * p[0][0]);
    return true;
  }

 private:
  double c_;
};

class Failing final : public CostTerm {
 public:
  std::string Name() const override { return "failing"; }
  std::vector<int> BlockSizes() const override { return {1}; }
  bool Evaluate(const double* const*, double*, double* const*) const override { return false; }
};

CostGraph MakeGraph() {
  CostGraph g;
  const int a = g.AddParameterBlock(2, "a");
  const int b = g.AddParameterBlock(1, "b");
  EXPECT_TRUE(g.AddCostTerm(std::make_unique<Pair>(), {a, b}).ok());
  EXPECT_TRUE(g.AddCostTerm(std::make_unique<Unary>(0.3), {b}).ok());
  EXPECT_TRUE(g.AddCostTerm(std::make_unique<Unary>(-0.7), {b}).ok());
  return g;
}

TEST(CostGraph, SumsTermsAndAccumulatesGradients) {
  CostGraph g = MakeGraph();
  ASSERT_EQ(g.num_parameters(), 3);
  std::vector<double> x = {0.4, -1.1, 0.9}, grad(3);
  double f = 0.0;
  ASSERT_TRUE(g.Evaluate(x, &f, grad));
  const double expected = std::pow(0.4 - 1.8, 2) + std::sin(-1.1) * 0.9 + std::exp(0.27) +
                          std::exp(-0.63);
  EXPECT_NEAR(f, expected, 1e-12);
  // Central finite differences of the aggregated objective.
  for (int i = 0; i < 3; ++i) {
    const double h = 1e-6;
    std::vector<double> xp = x, xm = x;
    xp[static_cast<size_t>(i)] += h;
    xm[static_cast<size_t>(i)] -= h;
    double fp = 0.0, fm = 0.0;
    ASSERT_TRUE(g.Evaluate(xp, &fp));
    ASSERT_TRUE(g.Evaluate(xm, &fm));
    EXPECT_NEAR(grad[static_cast<size_t>(i)], (fp - fm) / (2 * h), 1e-7) << "coordinate " << i;
  }
}

TEST(CostGraph, RejectsMismatchedBlocks) {
  CostGraph g;
  const int a = g.AddParameterBlock(2, "a");
  auto r = g.AddCostTerm(std::make_unique<Unary>(1.0), {a});  // wants size 1
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(g.AddCostTerm(std::make_unique<Unary>(1.0), {5}).ok());
  EXPECT_FALSE(g.AddCostTerm(std::make_unique<Unary>(1.0), {}).ok());
  EXPECT_TRUE(g.terms().empty());
}

TEST(CostGraph, FailedTermFailsEvaluation) {
  CostGraph g;
  const int a = g.AddParameterBlock(1, "a");
  ASSERT_TRUE(g.AddCostTerm(std::make_unique<Failing>(), {a}).ok());
  std::vector<double> x = {0.0};
  double f = 123.0;
  EXPECT_FALSE(g.Evaluate(x, &f));
  EXPECT_EQ(f, 123.0);
}

TEST(CostGraph, NonFiniteValueFailsEvaluation) {
  CostGraph g;
  const int a = g.AddParameterBlock(1, "a");
  ASSERT_TRUE(g.AddCostTerm(std::make_unique<Unary>(1000.0), {a}).ok());
  std::vector<double> x = {10.0};  // exp(10000) overflows
  double f = 0.0;
  EXPECT_FALSE(g.Evaluate(x, &f));
}

TEST(CostGraph, BoundsAndConstraints) {
  CostGraph g;
  const int a = g.AddParameterBlock(1, "a");
  ASSERT_TRUE(g.SetBounds(a, 0, -1.0, 1.0).ok());
  EXPECT_FALSE(g.SetBounds(a, 1, -1.0, 1.0).ok());
  EXPECT_FALSE(g.SetBounds(a, 0, 2.0, 1.0).ok());
  // constraint: exp(a) - e^0.5 <= 0  <=>  a <= 0.5
  class C final : public CostTerm {
   public:
    std::string Name() const override { return "a<=0.5"; }
    std::vector<int> BlockSizes() const override { return {1}; }
    bool Evaluate(const double* const* p, double* v, double* const* gr) const override {
      *v = std::exp(p[0][0]) - std::exp(0.5);
      if (gr != nullptr && gr[0] != nullptr) gr[0][0] = std::exp(p[0][0]);
      return true;
    }
  };
  ASSERT_TRUE(g.AddConstraint(std::make_unique<C>(), {a}).ok());
  EXPECT_TRUE(g.has_bounds());
  std::vector<double> x = {0.2};
  EXPECT_TRUE(g.IsFeasible(x));
  x[0] = 0.7;
  EXPECT_FALSE(g.IsFeasible(x));  // violates the constraint
  x[0] = -3.0;
  EXPECT_FALSE(g.IsFeasible(x));  // violates the bound
  g.ProjectOntoBounds(x);
  EXPECT_EQ(x[0], -1.0);
  double c = 0.0;
  std::vector<double> grad(1);
  ASSERT_TRUE(g.EvaluateConstraint(0, x, &c, grad));
  EXPECT_NEAR(c, std::exp(-1.0) - std::exp(0.5), 1e-12);
  EXPECT_NEAR(grad[0], std::exp(-1.0), 1e-12);
}

TEST(CostGraph, DotListsBlocksAndEdges) {
  const std::string dot = MakeGraph().ToDot();
  EXPECT_NE(dot.find("b0 [shape=ellipse, label=\"a (2)\"]"), std::string::npos);
  EXPECT_NE(dot.find("f0 -- b0"), std::string::npos);
  EXPECT_NE(dot.find("f0 -- b1"), std::string::npos);
  EXPECT_NE(dot.find("f2 -- b1"), std::string::npos);
  EXPECT_EQ(dot.find("f2 -- b0"), std::string::npos);
}

TEST(SolverSummary, UsableOnlyWhenNotWorseAndFinite) {
  SolverSummary s;
  s.solver = "gd";
  s.termination = TerminationType::kConverged;
  s.initial_objective = 1.0;
  s.final_objective = 0.5;
  EXPECT_TRUE(s.IsUsable());
  s.final_objective = 1.5;
  EXPECT_FALSE(s.IsUsable());
  s.final_objective = std::nan("");
  EXPECT_FALSE(s.IsUsable());
  s.final_objective = 0.5;
  s.termination = TerminationType::kNumericalFailure;
  EXPECT_FALSE(s.IsUsable());
  EXPECT_NE(s.BriefReport().find("gd: NUMERICAL_FAILURE"), std::string::npos);
}

}  // namespace
}  // namespace vantage
