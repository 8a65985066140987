#pragma once
// ParamReader: typed, key-checked reading of SolverParams into a solver's Options.
// Every error names the solver and the key; Finish() rejects keys nobody read.

#include <cstdint>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "vantage/common/status.h"
#include "vantage/solvers/solver_params.h"

namespace vantage::internal {

class ParamReader {
 public:
  ParamReader(std::string solver_name, const SolverParams& params)
      : solver_name_(std::move(solver_name)), params_(params) {}

  // Each Read leaves *out untouched when the key is absent.
  Status Read(const std::string& key, double* out);
  Status Read(const std::string& key, int* out);
  Status Read(const std::string& key, std::uint64_t* out);
  Status Read(const std::string& key, bool* out);
  // String restricted to `allowed` (exact match).
  Status ReadChoice(const std::string& key, const std::vector<std::string>& allowed,
                    std::string* out);

  // InvalidArgument if a key was never read; lists the valid keys.
  Status Finish() const;
  // InvalidArgument "solver '<name>': <message>" (for Options::IsValid failures).
  Status Invalid(const std::string& message) const;

 private:
  const std::string* Find(const std::string& key);
  Status Malformed(const std::string& key, const std::string& value, const char* expected) const;

  std::string solver_name_;
  const SolverParams& params_;
  std::set<std::string> known_keys_;
};

}  // namespace vantage::internal
