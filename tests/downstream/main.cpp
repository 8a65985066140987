// Uses the installed headers and libraries: a two-block cost graph evaluated through core.
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

#include "vantage/optim/cost_graph.h"

namespace {
class Square final : public vantage::CostTerm {
 public:
  std::string Name() const override { return "square"; }
  std::vector<int> BlockSizes() const override { return {1}; }
  bool Evaluate(const double* const* b, double* v, double* const* g) const override {
    *v = b[0][0] * b[0][0];
    if (g != nullptr && g[0] != nullptr) g[0][0] = 2.0 * b[0][0];
    return true;
  }
};
}  // namespace

int main() {
  vantage::CostGraph graph;
  const int a = graph.AddParameterBlock(1, "a");
  if (!graph.AddCostTerm(std::make_unique<Square>(), {a}).ok()) return 1;
  std::vector<double> x = {3.0}, grad(1);
  double f = 0.0;
  if (!graph.Evaluate(x, &f, grad) || std::abs(f - 9.0) > 1e-12 || std::abs(grad[0] - 6.0) > 1e-12) {
    std::cerr << "downstream: wrong value\n";
    return 1;
  }
  std::cout << "downstream OK\n";
  return 0;
}
