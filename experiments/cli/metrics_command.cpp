// `vantage ape` and `vantage rpe`: evo_ape / evo_rpe equivalents on TUM, KITTI and EuRoC files.
//
//   vantage ape tum gt.txt est.txt -a            # APE, SE(3) Umeyama alignment
//   vantage ape euroc data.csv est.tum -a -s --json
//   vantage rpe kitti gt.txt est.txt --delta 100 --delta-unit m -r angle_deg
//   vantage rpe tum gt.txt est.txt --delta 10 --delta-unit d --all-pairs
//
// Output: evo's title and statistics block (or one JSON object with --json). Bad input (file,
// line, option) is reported on stderr with exit code 1.
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "commands.h"
#include "vantage/experiments/json_number.h"
#include "vantage/metrics/evaluation.h"
#include "vantage/metrics/trajectory_io.h"

namespace vantage::cli {
namespace {

enum class Metric { kApe, kRpe };

// Command-line settings shared by the format subcommands of one metric (only one runs).
struct MetricSettings {
  std::string ref_file;
  std::string est_file;
  bool align = false;
  bool correct_scale = false;
  bool align_origin = false;
  int n_to_align = -1;
  double t_max_diff = AssociationOptions{}.max_diff;
  double t_offset = AssociationOptions{}.offset;
  std::string pose_relation = "trans_part";
  bool json = false;
  std::string save_aligned;
  // RPE only.
  double delta = RpeOptions{}.delta;
  std::string delta_unit = "f";
  bool all_pairs = false;
};

std::string Number(double v) {
  char buffer[64];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), v);
  return ec == std::errc() ? std::string(buffer, ptr) : std::string("null");
}

std::string Fixed6(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.6f", v);
  return buffer;
}

AlignmentType AlignmentTypeOf(const MetricSettings& s) {
  if (s.align) return s.correct_scale ? AlignmentType::kSim3 : AlignmentType::kSe3;
  return s.correct_scale ? AlignmentType::kScaleOnly : AlignmentType::kNone;
}

// evo's result title (main_ape.ape / main_rpe.rpe).
std::string Title(Metric metric, const MetricSettings& s, PoseRelation relation,
                  const RpeOptions& rpe) {
  std::string title = std::string(metric == Metric::kApe ? "APE" : "RPE") + " w.r.t. " +
                      PoseRelationDescription(relation) + " (" + PoseRelationUnit(relation) + ")";
  if (metric == Metric::kRpe) {
    title += std::string("\nfor delta = ") + Number(rpe.delta) + " (" +
             std::string(vantage::Name(rpe.delta_unit)) + ") using " +
             (rpe.all_pairs ? "all pairs" : "consecutive pairs");
  }
  switch (AlignmentTypeOf(s)) {
    case AlignmentType::kSe3:
      title += "\n(with SE(3) Umeyama alignment)";
      break;
    case AlignmentType::kSim3:
      title += "\n(with Sim(3) Umeyama alignment)";
      break;
    case AlignmentType::kScaleOnly:
      title += "\n(scale corrected)";
      break;
    case AlignmentType::kNone:
      if (!s.align_origin) title += "\n(not aligned)";
      break;
  }
  if ((s.align || s.correct_scale) && s.n_to_align != -1) {
    title += " (aligned poses: " + std::to_string(s.n_to_align) + ")";
  }
  if (s.align_origin) title += "\n(with origin alignment)";
  return title;
}

void PrintHuman(Metric metric, const MetricSettings& s, PoseRelation relation,
                const RpeOptions& rpe, const Evaluation& ev) {
  const ErrorStatistics& st = ev.result.stats;
  std::cout << Title(metric, s, relation, rpe) << "\n\n";
  const std::pair<const char*, double> rows[] = {
      {"max", st.max},   {"mean", st.mean}, {"median", st.median}, {"min", st.min},
      {"rmse", st.rmse}, {"sse", st.sse},   {"std", st.std}};
  for (const auto& [name, value] : rows) {
    char label[16];
    std::snprintf(label, sizeof(label), "%10s", name);
    std::cout << label << "\t" << Fixed6(value) << "\n";
  }
  std::cout << "\nmatched poses\t" << ev.num_matched << " of max. " << ev.max_possible_matches;
  if (ev.associated_by_time) {
    std::cout << " (t_max_diff " << Number(s.t_max_diff) << " s, t_offset " << Number(s.t_offset)
              << " s)";
  } else {
    std::cout << " (paired by index)";
  }
  std::cout << "\n";
  if (metric == Metric::kRpe) std::cout << "pose pairs\t" << ev.result.pairs.size() << "\n";
  if (AlignmentTypeOf(s) != AlignmentType::kNone || s.align_origin) {
    std::cout << "alignment scale\t" << Number(ev.alignment.scale) << "\n";
  }
}

nlohmann::ordered_json JsonMatrix(const Eigen::MatrixXd& m) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(JsonNumber(m(r, c)));
    rows.push_back(std::move(row));
  }
  return rows;
}

nlohmann::ordered_json JsonVector(const Eigen::Vector3d& v) {
  return {JsonNumber(v.x()), JsonNumber(v.y()), JsonNumber(v.z())};
}

void PrintJson(Metric metric, const MetricSettings& s, PoseRelation relation, const RpeOptions& rpe,
               const Evaluation& ev) {
  const ErrorStatistics& st = ev.result.stats;
  nlohmann::ordered_json j;
  j["metric"] = metric == Metric::kApe ? "ape" : "rpe";
  j["pose_relation"] = vantage::Name(relation);
  j["unit"] = PoseRelationUnit(relation);
  j["alignment"] = vantage::Name(AlignmentTypeOf(s));
  j["align_origin"] = s.align_origin;
  j["n_to_align"] = s.n_to_align;
  j["matched_poses"] = ev.num_matched;
  j["max_possible_matches"] = ev.max_possible_matches;
  j["associated_by_time"] = ev.associated_by_time;
  if (ev.associated_by_time) {
    j["t_max_diff"] = JsonNumber(s.t_max_diff);
    j["t_offset"] = JsonNumber(s.t_offset);
  }
  if (metric == Metric::kRpe) {
    j["delta"] = JsonNumber(rpe.delta);
    j["delta_unit"] = vantage::Name(rpe.delta_unit);
    j["all_pairs"] = rpe.all_pairs;
    j["pose_pairs"] = ev.result.pairs.size();
  }
  j["stats"] = {{"max", JsonNumber(st.max)},       {"mean", JsonNumber(st.mean)},
                {"median", JsonNumber(st.median)}, {"min", JsonNumber(st.min)},
                {"rmse", JsonNumber(st.rmse)},     {"sse", JsonNumber(st.sse)},
                {"std", JsonNumber(st.std)}};
  j["alignment_transform"] = {{"rotation", JsonMatrix(ev.alignment.rotation)},
                              {"translation", JsonVector(ev.alignment.translation)},
                              {"scale", JsonNumber(ev.alignment.scale)},
                              {"sim3", JsonMatrix(ev.alignment.ToMatrix())}};
  std::cout << j.dump(-1, ' ', /*ensure_ascii=*/false,
                      nlohmann::ordered_json::error_handler_t::replace)
            << "\n";
}

Status Run(Metric metric, TrajectoryFormat format, const MetricSettings& s) {
  StatusOr<PoseRelation> relation = ParsePoseRelation(s.pose_relation);
  if (!relation.ok()) return relation.status();
  RpeOptions rpe;
  rpe.relation = *relation;
  rpe.delta = s.delta;
  if (metric == Metric::kRpe) {
    StatusOr<DeltaUnit> unit = ParseDeltaUnit(s.delta_unit);
    if (!unit.ok()) return unit.status();
    rpe.delta_unit = *unit;
    rpe.all_pairs = s.all_pairs;
    std::string error;
    if (!rpe.IsValid(&error)) return Status::InvalidArgument(error);
  }
  EvaluationOptions options;
  options.association.max_diff = s.t_max_diff;
  options.association.offset = s.t_offset;
  options.alignment.type = AlignmentTypeOf(s);
  options.alignment.align_origin = s.align_origin;
  options.alignment.n_to_align = s.n_to_align;
  if (std::string error; !options.IsValid(&error)) return Status::InvalidArgument(error);

  // --save-aligned must not overwrite an input (the estimate would be lost).
  if (!s.save_aligned.empty()) {
    for (const std::string* input : {&s.ref_file, &s.est_file}) {
      std::error_code ec_same, ec_out, ec_in;
      const bool same_file = std::filesystem::equivalent(s.save_aligned, *input, ec_same);
      const std::filesystem::path out = std::filesystem::weakly_canonical(s.save_aligned, ec_out);
      const std::filesystem::path in = std::filesystem::weakly_canonical(*input, ec_in);
      if ((!ec_same && same_file) || (!ec_out && !ec_in && out == in)) {
        return Status::InvalidArgument("--save-aligned " + s.save_aligned + " is an input file (" +
                                       *input + "); refusing to overwrite it");
      }
    }
  }

  // evo: the EuRoC reference is the ground-truth CSV, the estimate a TUM file.
  const TrajectoryFormat est_format =
      format == TrajectoryFormat::kEuroc ? TrajectoryFormat::kTum : format;
  StatusOr<StampedTrajectory> ref = ReadTrajectory(s.ref_file, format);
  if (!ref.ok()) return ref.status();
  StatusOr<StampedTrajectory> est = ReadTrajectory(s.est_file, est_format);
  if (!est.ok()) return est.status();

  StatusOr<Evaluation> ev = metric == Metric::kApe ? EvaluateApe(*ref, *est, options, *relation)
                                                   : EvaluateRpe(*ref, *est, options, rpe);
  if (!ev.ok()) return ev.status();
  if (s.json) {
    PrintJson(metric, s, *relation, rpe, *ev);
  } else {
    PrintHuman(metric, s, *relation, rpe, *ev);
  }
  if (!s.save_aligned.empty()) {
    VANTAGE_RETURN_IF_ERROR(WriteTrajectory(s.save_aligned, ev->est_aligned, est_format));
    if (!s.json) std::cout << "aligned estimate saved to " << s.save_aligned << "\n";
  }
  return Status::Ok();
}

// CLI11 binds options to references: the settings are shared by the format subcommands and
// kept alive by their callbacks (so, as long as the app).
void AddFormatSubcommand(CLI::App& parent, Metric metric, TrajectoryFormat format,
                         const std::shared_ptr<MetricSettings>& settings, ExitCode& exit_code) {
  MetricSettings& s = *settings;
  const std::string name{vantage::Name(format)};
  const char* ref_help = format == TrajectoryFormat::kEuroc
                             ? "reference: EuRoC state ground-truth CSV"
                             : "reference trajectory file";
  const char* est_help = format == TrajectoryFormat::kEuroc
                             ? "estimated trajectory file (TUM format)"
                             : "estimated trajectory file";
  CLI::App* cmd = parent.add_subcommand(name, "Use " + name + " files");
  cmd->add_option("ref", s.ref_file, ref_help)->required();
  cmd->add_option("est", s.est_file, est_help)->required();
  cmd->add_flag("-a,--align", s.align, "SE(3) Umeyama alignment (with -s: Sim(3))");
  cmd->add_flag("-s,--correct-scale,--correct_scale", s.correct_scale,
                "correct the scale with Umeyama's method (alone: scale only)");
  cmd->add_flag("--align-origin,--align_origin", s.align_origin,
                "align the first estimate pose to the first reference pose");
  cmd->add_option("--n-to-align,--n_to_align", s.n_to_align,
                  "fit the alignment on the first N associated poses (-1: all)")
      ->capture_default_str();
  if (format != TrajectoryFormat::kKitti) {
    cmd->add_option("--t-max-diff,--t_max_diff", s.t_max_diff,
                    "maximum timestamp difference for association (s)")
        ->capture_default_str();
    cmd->add_option("--t-offset,--t_offset", s.t_offset,
                    "constant offset added to the estimate's timestamps (s)")
        ->capture_default_str();
  }
  cmd->add_option("-r,--pose-relation,--pose_relation", s.pose_relation, "pose relation")
      ->check(CLI::IsMember({"trans_part", "rot_part", "full", "angle_rad", "angle_deg"}))
      ->capture_default_str();
  if (metric == Metric::kRpe) {
    cmd->add_option("-d,--delta", s.delta, "delta between pose pairs")->capture_default_str();
    cmd->add_option("-u,--delta-unit,--delta_unit", s.delta_unit,
                    "unit of delta: f (frames), m (meters), d (degrees), r (radians)")
        ->check(CLI::IsMember({"f", "m", "d", "r"}))
        ->capture_default_str();
    cmd->add_flag("--all-pairs,--all_pairs", s.all_pairs,
                  "use all pairs with the delta (within 10 % for m, d, r) instead of "
                  "consecutive pairs");
  }
  cmd->add_flag("--json", s.json, "print one JSON object instead of the text report");
  cmd->add_option("--save-aligned,--save_aligned", s.save_aligned,
                  "write the associated, aligned estimate to FILE (estimate's format)");
  cmd->callback([metric, format, settings, &exit_code] {
    const Status status = Run(metric, format, *settings);
    if (!status.ok()) {
      std::cerr << "vantage " << (metric == Metric::kApe ? "ape" : "rpe")
                << ": error: " << status.message() << "\n";
      exit_code.value = 1;
      return;
    }
    exit_code.value = 0;
  });
}

void RegisterMetricCommand(CLI::App& app, Metric metric, ExitCode& exit_code) {
  const auto settings = std::make_shared<MetricSettings>();
  const bool ape = metric == Metric::kApe;
  CLI::App* cmd =
      app.add_subcommand(ape ? "ape" : "rpe", ape ? "Absolute pose error, evo_ape-equivalent"
                                                  : "Relative pose error, evo_rpe-equivalent");
  cmd->require_subcommand(1);
  for (const TrajectoryFormat format :
       {TrajectoryFormat::kTum, TrajectoryFormat::kKitti, TrajectoryFormat::kEuroc}) {
    AddFormatSubcommand(*cmd, metric, format, settings, exit_code);
  }
}

}  // namespace

void RegisterApeCommand(CLI::App& app, ExitCode& exit_code) {
  RegisterMetricCommand(app, Metric::kApe, exit_code);
}

void RegisterRpeCommand(CLI::App& app, ExitCode& exit_code) {
  RegisterMetricCommand(app, Metric::kRpe, exit_code);
}

}  // namespace vantage::cli
