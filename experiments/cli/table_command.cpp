// vantage table DIR... — merges result folders (shards) and renders tables.
#include <iostream>
#include <sstream>

#include "commands.h"
#include "vantage/experiments/results.h"
#include "vantage/experiments/run_parameters.h"
#include "vantage/experiments/table.h"

namespace vantage::cli {
namespace {

std::vector<std::string> SplitComma(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

struct Layout {
  const char* name;
  const char* description;
  std::vector<std::string> group_by;
  std::vector<std::string> metrics;
  std::vector<std::string> labels;
  bool transpose;
};

// The paper's table layouts and the ablation layout.
const std::vector<Layout>& Layouts() {
  static const std::vector<Layout> layouts = {
      {"table2", "Mean/RMSE APE per planner (paper Table II)", {"planner.name"},
       {"ape_mean", "ape_rmse"}, {"Mean (m)", "RMSE (m)"}, true},
      {"table3", "Max/Mean/Min/RMSE APE per planner (paper Table III)", {"planner.name"},
       {"ape_max", "ape_mean", "ape_min", "ape_rmse"},
       {"Max (m)", "Mean (m)", "Min (m)", "RMSE (m)"}, false},
      {"offset", "APE RMSE per planner and Sim1 offset (paper Fig. 10 data)",
       {"planner.name", "experiment.offset"}, {"ape_rmse"}, {"RMSE (m)"}, false},
      {"ablation",
       "solver x degree (other differing keys split the groups): APE, planning time, "
       "objective, iterations, mean abs(yaw), share of time abs(yaw) > pi/2, RMS yaw-command step",
       {"solver.name", "polynomial.degree"},
       {"ape_rmse", "planning_time_mean_ms", "objective_mean", "solver_iterations_mean",
        "yaw_abs_mean_rad", "yaw_behind_share", "yaw_command_step_rms_rad"},
       {"APE RMSE (m)", "plan time (ms)", "objective", "iterations", "mean abs(yaw) (rad)",
        "abs(yaw) > pi/2 share", "yaw step RMS (rad)"},
       false},
  };
  return layouts;
}

std::string MetricNames() {
  std::string out;
  for (const MetricInfo& m : RunMetrics()) out += (out.empty() ? "" : ", ") + std::string(m.name);
  return out;
}

}  // namespace

// The description of a table in the output format: Markdown lines (a paragraph above the
// table), LaTeX comments; CSV gets none (callers print it to stderr, the file stays CSV).
std::string FormatTableDescription(const std::string& text, TableFormat format) {
  if (format == TableFormat::kCsv) return "";
  if (format == TableFormat::kMarkdown) return text + "\n";
  std::string out;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) out += "% " + line + "\n";
  return out;
}

// NOLINTNEXTLINE(readability-function-size): CLI11 declarations, one per flag of `vantage table`
void RegisterTableCommand(CLI::App& app, ExitCode& exit_code) {
  struct Args {
    std::vector<std::string> dirs;
    std::string format = "md";
    std::string layout = "table2";
    std::string group_by;
    std::string metrics;
    int precision = 3;
    bool no_split = false;
  };
  auto args = std::make_shared<Args>();
  std::string layout_help = "table layout:";
  for (const Layout& l : Layouts()) layout_help += std::string(" ") + l.name + " (" + l.description + ");";
  layout_help += " custom (use --group-by and --metrics)";
  CLI::App* cmd = app.add_subcommand("table", "Merge result folders and render tables");
  cmd->add_option("dirs", args->dirs, "result folders (each with runs/*.json)")->required();
  cmd->add_option("--format", args->format, "md, csv or latex")->capture_default_str();
  cmd->add_option("--layout", args->layout, layout_help)->capture_default_str();
  cmd->add_option("--group-by", args->group_by,
                  "comma-separated run parameters: any config key (e.g. gimbal.max_rate), or "
                  "'config' (the base-config hash); replaces the layout's grouping");
  std::string metrics_help = "comma-separated metric names; replaces the layout's metrics. Valid:";
  for (const MetricInfo& m : RunMetrics()) metrics_help += std::string("\n  ") + m.name + ": " + m.what;
  cmd->add_option("--metrics", args->metrics, metrics_help);
  cmd->add_option("--precision", args->precision, "decimals")->check(CLI::Range(0, 12))->capture_default_str();
  cmd->add_flag("--no-split", args->no_split,
                "refuse (exit 1, naming the keys) instead of splitting groups whose runs differ in "
                "a run parameter");
  cmd->footer(
      "Runs are grouped by the layout's keys (or --group-by); runs that differ in any other run "
      "parameter are split into separate groups by those keys, never averaged. Every table "
      "states its scenario, offset, grouping and shared parameters (Markdown: above the table; "
      "LaTeX: as % comments; CSV: on stderr).");
  cmd->callback([args, &exit_code] {
    StatusOr<TableFormat> format = ParseTableFormat(args->format);
    if (!format.ok()) {
      std::cerr << "vantage table: " << format.status().message() << "\n";
      exit_code.value = 2;
      return;
    }
    TableOptions t;
    t.format = *format;
    t.precision = args->precision;
    t.split = !args->no_split;
    StatusOr<std::map<std::string, std::string>> defaults = DefaultParameterValues();
    if (!defaults.ok()) {
      std::cerr << "vantage table: " << defaults.status().message() << "\n";
      exit_code.value = 1;
      return;
    }
    t.defaults = *defaults;
    t.group_order = {"pas", "usv", "mst", "rsdt", "iglov"};  // the paper's column order
    bool found = false;
    for (const Layout& l : Layouts()) {
      if (args->layout == l.name) {
        t.group_by = l.group_by;
        t.metrics = l.metrics;
        t.metric_labels = l.labels;
        t.transpose = l.transpose;
        found = true;
      }
    }
    if (!args->group_by.empty()) t.group_by = SplitComma(args->group_by);
    if (!args->metrics.empty()) {
      t.metrics = SplitComma(args->metrics);
      t.metric_labels.clear();
    }
    if (!found && args->layout != "custom") {
      std::cerr << "vantage table: unknown layout '" << args->layout << "' (table2, table3, offset, ablation, custom)\n";
      exit_code.value = 2;
      return;
    }
    if (t.metrics.empty()) {
      std::cerr << "vantage table: no metrics (give --metrics; valid: " << MetricNames() << ")\n";
      exit_code.value = 2;
      return;
    }
    StatusOr<std::vector<RunRecord>> records = ReadRunRecords(args->dirs);
    if (!records.ok()) {
      std::cerr << "vantage table: " << records.status().message() << "\n";
      exit_code.value = 1;
      return;
    }
    if (Status st = CheckTableInput(*records, t); !st.ok()) {
      std::cerr << "vantage table: " << st.message() << "\n";
      exit_code.value = 1;
      return;
    }
    const std::string description = DescribeTable(*records, t);
    if (t.format == TableFormat::kCsv) std::cerr << description;
    std::cout << FormatTableDescription(description, t.format) << RenderTable(*records, t);
    exit_code.value = 0;
  });
}

}  // namespace vantage::cli
