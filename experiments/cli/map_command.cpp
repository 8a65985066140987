// `vantage map-stats`: builds an information map (paper Sec. III) from a generated point set
// and prints its statistics; optionally writes the layers as .ot heat maps and CSV.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "vantage/experiments/point_cloud_generator.h"
#include "vantage/map/information_map.h"
#include "vantage/map/map_export.h"

namespace vantage::cli {
namespace {

// Exit codes of this command.
constexpr int kExitOk = 0;
constexpr int kExitRuntimeError = 1;
constexpr int kExitBadArgument = 2;

struct MapStatsArgs {
  std::size_t points = PointCloudGeneratorOptions{}.num_points;
  std::uint64_t seed = PointCloudGeneratorOptions{}.seed;
  double resolution = InformationMapOptions{}.resolution;
  // Default camera: above the plane's centre at a gimbal height of 1.5 m.
  std::string camera = "0,0,1.5";
  std::string criterion{vantage::Name(FisherOptions{}.criterion)};
  std::string block{vantage::Name(FisherOptions{}.block)};
  std::string model{vantage::Name(FisherOptions{}.model)};
  std::string export_dir;
};

bool ParseVector3(const std::string& text, Eigen::Vector3d* out) {
  std::istringstream in(text);
  for (int i = 0; i < 3; ++i) {
    std::string field;
    if (!std::getline(in, field, ',')) return false;
    try {
      std::size_t used = 0;
      (*out)[i] = std::stod(field, &used);
      if (used != field.size()) return false;
    } catch (const std::exception&) {
      return false;
    }
  }
  std::string rest;
  return !std::getline(in, rest) && out->allFinite();
}

struct Summary {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  double sum = 0.0;
  std::size_t n = 0;
  void Add(double v) {
    min = std::min(min, v);
    max = std::max(max, v);
    sum += v;
    ++n;
  }
  double mean() const { return n == 0 ? 0.0 : sum / static_cast<double>(n); }
};

// Value at quantile q of sorted values (nearest rank).
int Quantile(const std::vector<int>& sorted, double q) {
  if (sorted.empty()) return 0;
  const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(i, 1, sorted.size()) - 1];
}

// The three information layers as OctoMap files and one CSV in `dir` (map-stats --export).
int ExportLayers(const InformationMap& map, const Eigen::Vector3d& camera, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    std::cerr << "map-stats: cannot create export directory '" << dir << "': " << ec.message()
              << "\n";
    return kExitRuntimeError;
  }
  for (InformationLayer layer :
       {InformationLayer::kFisher, InformationLayer::kDistribution, InformationLayer::kWeighted}) {
    const std::string path =
        (std::filesystem::path(dir) / (std::string(vantage::Name(layer)) + ".ot")).string();
    LayerExportSummary summary;
    const Status s = WriteLayerOcTree(map, layer, camera, path, &summary);
    if (!s.ok()) {
      std::cerr << "map-stats: " << s.ToString() << "\n";
      return kExitRuntimeError;
    }
    std::cout << "  wrote " << path << " (blue " << summary.min_value << " .. red "
              << summary.max_value << ")\n";
  }
  const std::string csv = (std::filesystem::path(dir) / "layers.csv").string();
  const Status s = WriteLayersCsv(map, camera, csv);
  if (!s.ok()) {
    std::cerr << "map-stats: " << s.ToString() << "\n";
    return kExitRuntimeError;
  }
  std::cout << "  wrote " << csv << "\n";
  return kExitOk;
}

// The camera and the map options of map-stats; false, after a message, on a bad value.
bool ReadMapStatsOptions(const MapStatsArgs& args, Eigen::Vector3d* camera,
                         InformationMapOptions* map_options) {
  if (!ParseVector3(args.camera, camera)) {
    std::cerr << "map-stats: --camera expects three finite numbers x,y,z (got '" << args.camera
              << "')\n";
    return false;
  }
  map_options->resolution = args.resolution;
  const auto criterion = vantage::Parse<FisherCriterion>(args.criterion);
  const auto block = vantage::Parse<FisherBlock>(args.block);
  const auto model = vantage::Parse<MeasurementModel>(args.model);
  if (!criterion || !block || !model) {
    std::cerr << "map-stats: "
              << (!criterion ? "--criterion '" + args.criterion + "': expected one of " +
                                   NameList<FisherCriterion>()
                  : !block
                      ? "--block '" + args.block + "': expected one of " + NameList<FisherBlock>()
                      : "--model '" + args.model + "': expected one of " +
                            NameList<MeasurementModel>())
              << "\n";
    return false;
  }
  map_options->fisher.criterion = *criterion;
  map_options->fisher.block = *block;
  map_options->fisher.model = *model;
  return true;
}

// The layers' min, mean and max over the voxels (paper Eq. 5, 8 and 9).
void PrintLayerSummaries(const Summary& fisher, const Summary& distribution,
                         const Summary& weighted) {
  auto print = [](const char* name, const Summary& s) {
    std::cout << "  " << std::left << std::setw(16) << name << std::right << "min " << s.min
              << "  mean " << s.mean() << "  max " << s.max << "\n";
  };
  print("I^F (Eq. 5)", fisher);
  print("I^D (Eq. 8)", distribution);
  print("I (Eq. 9)", weighted);
}

int RunMapStats(const MapStatsArgs& args) {
  Eigen::Vector3d camera;
  InformationMapOptions map_options;
  if (!ReadMapStatsOptions(args, &camera, &map_options)) return kExitBadArgument;

  PointCloudGeneratorOptions generator;
  generator.num_points = args.points;
  generator.seed = args.seed;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  StatusOr<std::vector<GeneratedPoint>> points = GeneratePointCloud(generator);
  if (!points.ok()) {
    std::cerr << "map-stats: " << points.status().ToString() << "\n";
    return kExitRuntimeError;
  }
  StatusOr<InformationMap> created = InformationMap::Create(map_options);
  if (!created.ok()) {
    std::cerr << "map-stats: " << created.status().ToString() << "\n";
    return kExitBadArgument;
  }
  InformationMap& map = *created;
  const auto t1 = Clock::now();
  const std::clock_t cpu1 = std::clock();
  for (std::size_t i = 0; i < points->size(); ++i) {
    const Status s = map.Insert(i, (*points)[i].position);
    if (!s.ok()) {
      std::cerr << "map-stats: " << s.ToString() << "\n";
      return kExitRuntimeError;
    }
  }
  const auto t2 = Clock::now();
  const std::clock_t cpu2 = std::clock();
  // CPU time as well as wall time: on a shared machine the wall time includes waiting.
  const double insert_cpu_s = static_cast<double>(cpu2 - cpu1) / CLOCKS_PER_SEC;
  const double generate_s = std::chrono::duration<double>(t1 - t0).count();
  const double insert_s = std::chrono::duration<double>(t2 - t1).count();

  std::size_t per_region[3] = {0, 0, 0};
  for (const GeneratedPoint& p : *points) ++per_region[static_cast<int>(p.region)];

  std::vector<int> counts;
  counts.reserve(map.num_voxels());
  Summary fisher, distribution, weighted;
  map.ForEachVoxel([&](const VoxelView& v) {
    counts.push_back(v.count);
    fisher.Add(map.Fisher(camera, v.key));
    distribution.Add(v.distribution);
    weighted.Add(map.Weighted(camera, v.key));
  });
  std::sort(counts.begin(), counts.end());

  std::cout << std::setprecision(6);
  std::cout << "information map (paper Sec. III)\n"
            << "  seed " << args.seed << ", resolution " << map.resolution() << " m, Fisher "
            << vantage::Name(map_options.fisher.model) << "/"
            << vantage::Name(map_options.fisher.criterion) << "/"
            << vantage::Name(map_options.fisher.block) << ", camera (" << camera.x() << ", "
            << camera.y() << ", " << camera.z() << ")\n"
            << "  points          " << map.num_points() << " (grass " << per_region[0]
            << ", textureless " << per_region[1] << ", clusters " << per_region[2] << ")\n"
            << "  voxels          " << map.num_voxels() << "\n"
            << "  points/voxel    min " << Quantile(counts, 0.0) << "  p10 "
            << Quantile(counts, 0.1) << "  median " << Quantile(counts, 0.5) << "  p90 "
            << Quantile(counts, 0.9) << "  max " << Quantile(counts, 1.0) << "  mean "
            << (counts.empty() ? 0.0 : double(map.num_points()) / double(counts.size())) << "\n";
  if (!counts.empty()) PrintLayerSummaries(fisher, distribution, weighted);
  std::cout << "  generation      " << generate_s * 1e3 << " ms\n"
            << "  insertion       " << insert_s * 1e3 << " ms wall, " << insert_cpu_s * 1e3
            << " ms CPU ("
            << (insert_cpu_s > 0 ? double(map.num_points()) / insert_cpu_s / 1e6 : 0.0)
            << " M points/s CPU)\n";

  if (!args.export_dir.empty()) return ExportLayers(map, camera, args.export_dir);
  return kExitOk;
}

}  // namespace

void RegisterMapStatsCommand(CLI::App& app, ExitCode& exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "map-stats", "Build an information map from a generated point set and print its statistics");
  auto args = std::make_shared<MapStatsArgs>();
  cmd->add_option("--points", args->points, "Number of generated points")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Generator seed")->capture_default_str();
  cmd->add_option("--resolution", args->resolution, "Voxel edge length [m] (Table I: 0.4)")
      ->capture_default_str();
  cmd->add_option("--camera", args->camera, "Camera position x,y,z [m]")->capture_default_str();
  cmd->add_option("--criterion", args->criterion,
                  "Fisher criterion: " + NameList<FisherCriterion>("|"))
      ->capture_default_str();
  cmd->add_option("--block", args->block, "FIM block: " + NameList<FisherBlock>("|"))
      ->capture_default_str();
  cmd->add_option("--model", args->model, "Measurement model: " + NameList<MeasurementModel>("|"))
      ->capture_default_str();
  cmd->add_option("--export-dir", args->export_dir,
                  "Write fisher.ot, distribution.ot, weighted.ot and layers.csv here");
  cmd->callback([args, &exit_code] { exit_code.value = RunMapStats(*args); });
}

}  // namespace vantage::cli
