#include "vantage/experiments/table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

namespace vantage {

StatusOr<TableFormat> ParseTableFormat(const std::string& name) {
  if (name == "md" || name == "markdown") return TableFormat::kMarkdown;
  if (name == "csv") return TableFormat::kCsv;
  if (name == "latex" || name == "tex") return TableFormat::kLatex;
  return Status::InvalidArgument("unknown table format '" + name + "' (md, csv, latex)");
}

double StudentT975(int dof) {
  // Exact to 3 decimals for dof <= 30 (standard tables); Cornish–Fisher expansion beyond,
  // which agrees with the tables to better than 1e-3 there.
  static constexpr double kTable[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                      2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                                      2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                                      2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
  constexpr int kTableSize = static_cast<int>(sizeof(kTable) / sizeof(kTable[0]));
  if (dof < 1) return std::nan("");
  if (dof <= kTableSize) return kTable[dof - 1];
  constexpr double z = 1.959963984540054;  // standard normal 0.975 quantile
  const double n = dof;
  return z + (z * z * z + z) / (4 * n) + (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96 * n * n);
}

CellStats ComputeCellStats(const std::vector<const RunRecord*>& runs, const std::string& metric) {
  CellStats s;
  s.runs = static_cast<int>(runs.size());
  std::vector<double> values;
  for (const RunRecord* r : runs) {
    if (r->outcome != RunOutcome::kOk) {
      ++s.failures;
      continue;
    }
    auto it = r->metrics.find(metric);
    if (it != r->metrics.end() && std::isfinite(it->second)) values.push_back(it->second);
  }
  s.n = static_cast<int>(values.size());
  if (s.n == 0) return s;
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / s.n;
  if (s.n >= 2) {
    double ss = 0.0;
    for (double v : values) ss += (v - s.mean) * (v - s.mean);
    const double sd = std::sqrt(ss / (s.n - 1));
    s.ci95 = StudentT975(s.n - 1) * sd / std::sqrt(static_cast<double>(s.n));
  }
  return s;
}

namespace {

std::string FormatCell(const CellStats& c, int precision, TableFormat format) {
  std::string out;
  char buf[64];
  if (c.n == 0) {
    out = "—";
  } else {
    std::snprintf(buf, sizeof(buf), "%.*f", precision, c.mean);
    out = buf;
    if (c.n >= 2) {
      std::snprintf(buf, sizeof(buf), "%.*f", precision, c.ci95);
      out += format == TableFormat::kLatex ? std::string(" $\\pm$ ") + buf : std::string(" ± ") + buf;
    }
  }
  if (c.failures > 0) {
    std::snprintf(buf, sizeof(buf), " (%d/%d failed)", c.failures, c.runs);
    out += buf;
  }
  return out;
}

std::string Row(const std::vector<std::string>& cells, TableFormat format) {
  std::string out;
  for (size_t i = 0; i < cells.size(); ++i) {
    switch (format) {
      case TableFormat::kMarkdown: out += (i == 0 ? "| " : " | ") + cells[i]; break;
      case TableFormat::kCsv: {
        const bool quote = cells[i].find_first_of(",\"") != std::string::npos;
        std::string c = cells[i];
        if (quote) {
          std::string q = "\"";
          for (char ch : c) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
          c = q + "\"";
        }
        out += (i == 0 ? "" : ",") + c;
        break;
      }
      case TableFormat::kLatex: out += (i == 0 ? "" : " & ") + cells[i]; break;
    }
  }
  if (format == TableFormat::kMarkdown) out += " |";
  if (format == TableFormat::kLatex) out += " \\\\";
  return out + "\n";
}

}  // namespace

Status CheckTableInput(const std::vector<RunRecord>& records, const TableOptions& options) {
  for (const std::string& m : options.metrics) {
    bool seen = false;
    for (const RunRecord& r : records) seen = seen || r.metrics.count(m) != 0;
    if (!seen && !records.empty()) {
      return Status::FailedPrecondition("no run has the metric '" + m + "'");
    }
  }
  // group name -> (params outside group_by of its first record, that record's id)
  std::map<std::string, std::pair<std::map<std::string, std::string>, std::string>> first;
  for (const RunRecord& r : records) {
    std::string name;
    std::map<std::string, std::string> rest = r.params;
    for (const std::string& key : options.group_by) {
      auto it = r.params.find(key);
      name += (name.empty() ? "" : ", ") + (it == r.params.end() ? std::string("-") : it->second);
      rest.erase(key);
    }
    if (name.empty()) name = "all";
    auto [it, inserted] = first.emplace(name, std::make_pair(rest, r.run_id));
    if (inserted || it->second.first == rest) continue;
    std::set<std::string> keys;
    for (const auto& [k, v] : rest) {
      auto o = it->second.first.find(k);
      if (o == it->second.first.end() || o->second != v) keys.insert(k);
    }
    for (const auto& [k, v] : it->second.first) {
      if (!rest.count(k)) keys.insert(k);
    }
    std::string list;
    for (const std::string& k : keys) {
      auto a = it->second.first.find(k);
      auto b = rest.find(k);
      list += (list.empty() ? "" : ", ") + k + " (" +
              (a == it->second.first.end() ? std::string("unset") : a->second) + " vs " +
              (b == rest.end() ? std::string("unset") : b->second) + ")";
    }
    return Status::FailedPrecondition(
        "the cell '" + name + "' would pool runs of different configurations (" +
        it->second.second + " and " + r.run_id + " differ in " + list +
        "); add the keys to --group-by, or table the folders separately");
  }
  return Status::Ok();
}

std::string RenderTable(const std::vector<RunRecord>& records, const TableOptions& options) {
  // Groups in first-seen order of sorted records (records come sorted by run id).
  std::vector<std::string> group_names;
  std::map<std::string, std::vector<const RunRecord*>> groups;
  for (const RunRecord& r : records) {
    std::string name;
    for (const std::string& key : options.group_by) {
      auto it = r.params.find(key);
      name += (name.empty() ? "" : ", ") + (it == r.params.end() ? std::string("-") : it->second);
    }
    if (name.empty()) name = "all";
    if (!groups.count(name)) group_names.push_back(name);
    groups[name].push_back(&r);
  }
  std::stable_sort(group_names.begin(), group_names.end(), [&](const std::string& a, const std::string& b) {
    auto rank = [&](const std::string& g) {
      auto it = std::find(options.group_order.begin(), options.group_order.end(), g);
      return static_cast<size_t>(it - options.group_order.begin());
    };
    return rank(a) < rank(b);
  });
  std::map<std::string, std::vector<CellStats>> stats;
  for (const std::string& g : group_names) {
    for (const std::string& m : options.metrics) stats[g].push_back(ComputeCellStats(groups[g], m));
  }
  std::vector<std::string> labels = options.metric_labels.size() == options.metrics.size()
                                        ? options.metric_labels
                                        : options.metrics;
  std::string group_label;
  for (const std::string& k : options.group_by) group_label += (group_label.empty() ? "" : ", ") + k;
  if (group_label.empty()) group_label = "group";

  std::vector<std::vector<std::string>> rows;
  if (!options.transpose) {
    std::vector<std::string> header = {group_label};
    header.insert(header.end(), labels.begin(), labels.end());
    rows.push_back(header);
    for (const std::string& g : group_names) {
      std::vector<std::string> row = {g};
      for (const CellStats& c : stats[g]) row.push_back(FormatCell(c, options.precision, options.format));
      rows.push_back(row);
    }
  } else {
    std::vector<std::string> header = {""};
    header.insert(header.end(), group_names.begin(), group_names.end());
    rows.push_back(header);
    for (size_t m = 0; m < options.metrics.size(); ++m) {
      std::vector<std::string> row = {labels[m]};
      for (const std::string& g : group_names) {
        row.push_back(FormatCell(stats[g][m], options.precision, options.format));
      }
      rows.push_back(row);
    }
  }

  std::ostringstream out;
  const size_t columns = rows.front().size();
  if (options.format == TableFormat::kLatex) {
    out << "\\begin{tabular}{l" << std::string(columns - 1, 'c') << "}\n\\hline\n";
  }
  for (size_t i = 0; i < rows.size(); ++i) {
    out << Row(rows[i], options.format);
    if (i == 0 && options.format == TableFormat::kMarkdown) {
      std::vector<std::string> rule(columns, "---");
      out << Row(rule, options.format);
    }
    if (i == 0 && options.format == TableFormat::kLatex) out << "\\hline\n";
  }
  if (options.format == TableFormat::kLatex) out << "\\hline\n\\end{tabular}\n";
  return out.str();
}

}  // namespace vantage
