// vantage table DIR... — merges result folders (shards) and renders tables.
#include <iostream>
#include <sstream>

#include "commands.h"
#include "vantage/experiments/results.h"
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
      {"ablation", "solver x degree: APE, planning time, objective, iterations",
       {"solver.name", "polynomial.degree"},
       {"ape_rmse", "planning_time_mean_ms", "objective_mean", "solver_iterations_mean"},
       {"APE RMSE (m)", "plan time (ms)", "objective", "iterations"}, false},
  };
  return layouts;
}

}  // namespace

void RegisterTableCommand(CLI::App& app, ExitCode& exit_code) {
  struct Args {
    std::vector<std::string> dirs;
    std::string format = "md";
    std::string layout = "table2";
    std::string group_by;
    std::string metrics;
    int precision = 3;
  };
  auto args = std::make_shared<Args>();
  std::string layout_help = "table layout:";
  for (const Layout& l : Layouts()) layout_help += std::string(" ") + l.name + " (" + l.description + ");";
  layout_help += " custom (use --group-by and --metrics)";
  CLI::App* cmd = app.add_subcommand("table", "Merge result folders and render tables");
  cmd->add_option("dirs", args->dirs, "result folders (each with runs/*.json)")->required();
  cmd->add_option("--format", args->format, "md, csv or latex");
  cmd->add_option("--layout", args->layout, layout_help);
  cmd->add_option("--group-by", args->group_by, "comma-separated parameter keys (custom layout)");
  cmd->add_option("--metrics", args->metrics, "comma-separated metric names (custom layout)");
  cmd->add_option("--precision", args->precision, "decimals")->check(CLI::Range(0, 12));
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
      std::cerr << "vantage table: no metrics (give --metrics)\n";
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
    std::cout << RenderTable(*records, t);
    exit_code.value = 0;
  });
}

}  // namespace vantage::cli
