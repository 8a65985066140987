#include "vantage/optim/cost_graph.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace vantage {
namespace {

// Block count up to which a term's parameter / gradient pointer arrays live on the stack.
constexpr size_t kInlineArity = 8;

}  // namespace

int CostGraph::AddParameterBlock(int size, std::string name) {
  if (size < 1) size = 1;  // a zero-size block is meaningless; documented as size >= 1
  BlockInfo info{std::move(name), size, num_parameters_};
  blocks_.push_back(std::move(info));
  num_parameters_ += size;
  lower_.resize(static_cast<size_t>(num_parameters_), -kInfinity);
  upper_.resize(static_cast<size_t>(num_parameters_), kInfinity);
  return num_blocks() - 1;
}

Status CostGraph::SetBounds(int block, int coord, double lower, double upper) {
  if (block < 0 || block >= num_blocks()) {
    return Status::NotFound("no parameter block " + std::to_string(block));
  }
  const BlockInfo& b = blocks_[static_cast<size_t>(block)];
  if (coord < 0 || coord >= b.size) {
    return Status::InvalidArgument("block '" + b.name + "' has no coordinate " +
                                   std::to_string(coord));
  }
  if (std::isnan(lower) || std::isnan(upper) || lower > upper) {
    return Status::InvalidArgument("invalid bounds for block '" + b.name + "'");
  }
  lower_[static_cast<size_t>(b.offset + coord)] = lower;
  upper_[static_cast<size_t>(b.offset + coord)] = upper;
  return Status::Ok();
}

StatusOr<int> CostGraph::AddEntry(std::vector<TermEntry>* list, std::unique_ptr<CostTerm> term,
                                  std::vector<int> blocks) {
  if (!term) return Status::InvalidArgument("null cost term");
  const std::vector<int> sizes = term->BlockSizes();
  if (sizes.size() != blocks.size()) {
    return Status::InvalidArgument("term '" + term->Name() + "' reads " +
                                   std::to_string(sizes.size()) + " blocks but was given " +
                                   std::to_string(blocks.size()));
  }
  for (size_t k = 0; k < blocks.size(); ++k) {
    if (blocks[k] < 0 || blocks[k] >= num_blocks()) {
      return Status::NotFound("term '" + term->Name() + "': no parameter block " +
                              std::to_string(blocks[k]));
    }
    if (blocks_[static_cast<size_t>(blocks[k])].size != sizes[k]) {
      return Status::InvalidArgument("term '" + term->Name() + "': block '" +
                                     blocks_[static_cast<size_t>(blocks[k])].name + "' has size " +
                                     std::to_string(blocks_[static_cast<size_t>(blocks[k])].size) +
                                     ", term expects " + std::to_string(sizes[k]));
    }
  }
  list->push_back(TermEntry{std::move(term), std::move(blocks)});
  return static_cast<int>(list->size()) - 1;
}

StatusOr<int> CostGraph::AddCostTerm(std::unique_ptr<CostTerm> term, std::vector<int> blocks) {
  return AddEntry(&terms_, std::move(term), std::move(blocks));
}

StatusOr<int> CostGraph::AddConstraint(std::unique_ptr<CostTerm> term, std::vector<int> blocks) {
  return AddEntry(&constraints_, std::move(term), std::move(blocks));
}

bool CostGraph::has_bounds() const {
  return std::any_of(lower_.begin(), lower_.end(), [](double v) { return std::isfinite(v); }) ||
         std::any_of(upper_.begin(), upper_.end(), [](double v) { return std::isfinite(v); });
}

bool CostGraph::EvaluateEntry(const TermEntry& e, std::span<const double> x, double* value,
                              std::span<double> gradient, std::vector<double>* scratch) const {
  const size_t n = e.blocks.size();
  // Per-term pointer arrays on the stack for the usual small arities (the planning graphs'
  // terms read 1-3 blocks); larger arities fall back to the heap. The gradient scratch only
  // grows, so a whole Evaluate allocates at most once.
  std::array<const double*, kInlineArity> params_inline;
  std::array<double*, kInlineArity> grads_inline;
  std::vector<const double*> params_heap;
  std::vector<double*> grads_heap;
  const double** params = params_inline.data();
  double** grads = grads_inline.data();
  if (n > kInlineArity) {
    params_heap.resize(n);
    grads_heap.resize(n);
    params = params_heap.data();
    grads = grads_heap.data();
  }
  size_t scratch_size = 0;
  for (size_t k = 0; k < n; ++k) {
    scratch_size += static_cast<size_t>(blocks_[static_cast<size_t>(e.blocks[k])].size);
  }
  if (!gradient.empty()) {
    if (scratch->size() < scratch_size) scratch->resize(scratch_size);
    std::fill_n(scratch->begin(), scratch_size, 0.0);
  }
  size_t cursor = 0;
  for (size_t k = 0; k < n; ++k) {
    const BlockInfo& b = blocks_[static_cast<size_t>(e.blocks[k])];
    params[k] = x.data() + b.offset;
    grads[k] = nullptr;
    if (!gradient.empty()) {
      grads[k] = scratch->data() + cursor;
      cursor += static_cast<size_t>(b.size);
    }
  }
  double v = 0.0;
  if (!e.term->Evaluate(params, &v, gradient.empty() ? nullptr : grads)) {
    return false;
  }
  if (!std::isfinite(v)) return false;
  *value += v;
  if (!gradient.empty()) {
    for (size_t k = 0; k < n; ++k) {
      const BlockInfo& b = blocks_[static_cast<size_t>(e.blocks[k])];
      for (int j = 0; j < b.size; ++j) gradient[static_cast<size_t>(b.offset + j)] += grads[k][j];
    }
  }
  return true;
}

bool CostGraph::Evaluate(std::span<const double> x, double* value,
                         std::span<double> gradient) const {
  if (x.size() != static_cast<size_t>(num_parameters_)) return false;
  if (!gradient.empty() && gradient.size() != x.size()) return false;
  std::fill(gradient.begin(), gradient.end(), 0.0);
  std::vector<double> scratch;
  double total = 0.0;
  for (const TermEntry& e : terms_) {
    if (!EvaluateEntry(e, x, &total, gradient, &scratch)) return false;
  }
  for (double g : gradient) {
    if (!std::isfinite(g)) return false;
  }
  *value = total;
  return std::isfinite(total);
}

bool CostGraph::EvaluateConstraint(int index, std::span<const double> x, double* value,
                                   std::span<double> gradient) const {
  if (index < 0 || index >= static_cast<int>(constraints_.size())) return false;
  if (x.size() != static_cast<size_t>(num_parameters_)) return false;
  if (!gradient.empty() && gradient.size() != x.size()) return false;
  std::fill(gradient.begin(), gradient.end(), 0.0);
  std::vector<double> scratch;
  double v = 0.0;
  if (!EvaluateEntry(constraints_[static_cast<size_t>(index)], x, &v, gradient, &scratch)) {
    return false;
  }
  *value = v;
  return true;
}

bool CostGraph::IsFeasible(std::span<const double> x, double tolerance) const {
  if (x.size() != static_cast<size_t>(num_parameters_)) return false;
  for (size_t i = 0; i < x.size(); ++i) {
    if (x[i] < lower_[i] - tolerance || x[i] > upper_[i] + tolerance) return false;
  }
  for (int c = 0; c < static_cast<int>(constraints_.size()); ++c) {
    double v = 0.0;
    if (!EvaluateConstraint(c, x, &v) || v > tolerance) return false;
  }
  return true;
}

void CostGraph::ProjectOntoBounds(std::span<double> x) const {
  const size_t n = std::min(x.size(), lower_.size());
  for (size_t i = 0; i < n; ++i) x[i] = std::clamp(x[i], lower_[i], upper_[i]);
}

std::string CostGraph::ToDot() const {
  std::ostringstream out;
  out << "graph cost_graph {\n  node [fontname=\"Helvetica\"];\n";
  for (int i = 0; i < num_blocks(); ++i) {
    out << "  b" << i << " [shape=ellipse, label=\"" << blocks_[static_cast<size_t>(i)].name << " ("
        << blocks_[static_cast<size_t>(i)].size << ")\"];\n";
  }
  auto emit = [&out](const std::vector<TermEntry>& list, const char* prefix, const char* shape) {
    for (size_t k = 0; k < list.size(); ++k) {
      out << "  " << prefix << k << " [shape=" << shape << ", label=\"" << list[k].term->Name()
          << "\"];\n";
      for (int b : list[k].blocks) out << "  " << prefix << k << " -- b" << b << ";\n";
    }
  };
  emit(terms_, "f", "box");
  emit(constraints_, "c", "diamond");
  out << "}\n";
  return out.str();
}

}  // namespace vantage
