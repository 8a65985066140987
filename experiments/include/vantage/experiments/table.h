#pragma once
// Tables of run records: per group (e.g. planner), each metric's mean over seeds with a 95%
// confidence interval, and failures as k/N.
//
// The 95% CI is the Student-t interval of the mean over the runs that finished (outcome ok):
// mean ± t_{0.975, n−1} · s / √n with s the sample standard deviation (n ≥ 2; a single run
// has no interval). Runs that lost tracking or failed count in the failure column, never in
// the mean.
//
// Usage:
//   TableOptions t;
//   t.group_by = {"planner.name"};
//   t.metrics = {"ape_mean", "ape_rmse"};
//   t.transpose = true;  // the paper's Table II: metrics as rows, planners as columns
//   std::cout << RenderTable(records, t);

#include <string>
#include <vector>

#include "vantage/experiments/results.h"

namespace vantage {

enum class TableFormat { kMarkdown, kCsv, kLatex };
StatusOr<TableFormat> ParseTableFormat(const std::string& name);

struct CellStats {
  int runs = 0;      // runs in the group
  int failures = 0;  // outcome != ok
  int n = 0;         // finished runs with a finite value of the metric
  double mean = 0.0;
  double ci95 = 0.0;  // half-width; 0 when n < 2
};

// Two-sided 95% Student-t quantile t_{0.975, dof}, dof >= 1.
double StudentT975(int dof);
CellStats ComputeCellStats(const std::vector<const RunRecord*>& runs, const std::string& metric);

struct TableOptions {
  std::vector<std::string> group_by;  // params keys defining a row (empty: one group)
  std::vector<std::string> metrics;   // metric names (columns)
  TableFormat format = TableFormat::kMarkdown;
  bool transpose = false;  // metrics as rows, groups as columns
  int precision = 3;       // decimals
  // Optional display names for the metrics (same length as metrics, or empty).
  std::vector<std::string> metric_labels;
  // Groups named here come first, in this order (e.g. the paper's planner order); the rest
  // follow in the order of the records.
  std::vector<std::string> group_order;
};

std::string RenderTable(const std::vector<RunRecord>& records, const TableOptions& options);

// A cell may pool only repetitions of one configuration (runs that differ in their seed).
// kFailedPrecondition naming the group and the parameter keys whose values differ inside it
// ("config" is the hash of the base configuration, see config-<hash>.yaml in the folder), or
// naming a metric that no record has.
Status CheckTableInput(const std::vector<RunRecord>& records, const TableOptions& options);

}  // namespace vantage
