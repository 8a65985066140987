#include "vantage/metrics/trajectory_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <system_error>
#include <vector>

#include "vantage/io/bounded_input.h"
#include "vantage/metrics/trajectory.h"

namespace vantage {
namespace {

// Field counts of the formats.
constexpr std::size_t kTumFields = 8;        // t tx ty tz qx qy qz qw
constexpr std::size_t kKittiFields = 12;     // 3×4 [R | t], row-major
constexpr std::size_t kEurocPoseFields = 8;  // t_ns px py pz qw qx qy qz (then optional extras)
// evo.core.transformations._EPS: quaternions with ‖q‖² below this become the identity in evo;
// we reject them instead.
constexpr double kMinQuaternionSquaredNorm = 4.0 * std::numeric_limits<double>::epsilon();
constexpr double kNanosecondsPerSecond = 1e9;
constexpr double kMaxAbsTrajectoryValue = 1e100;

std::string Where(const std::string& path, std::size_t line) {
  return path + ":" + std::to_string(line) + ": ";
}

bool IsBlank(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsBlank(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsBlank(s.back())) s.remove_suffix(1);
  return s;
}

// Whitespace-separated fields (TUM, KITTI) when separator == ' ', else fields between
// separators with surrounding blanks trimmed (EuRoC CSV; an empty field stays a field).
std::vector<std::string_view> SplitFields(std::string_view line, char separator) {
  std::vector<std::string_view> fields;
  if (separator == ' ') {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && IsBlank(line[i])) ++i;
      const std::size_t start = i;
      while (i < line.size() && !IsBlank(line[i])) ++i;
      if (i > start) fields.push_back(line.substr(start, i - start));
    }
  } else {
    std::size_t start = 0;
    while (true) {
      const std::size_t end = line.find(separator, start);
      fields.push_back(Trim(line.substr(start, end == std::string_view::npos ? end : end - start)));
      if (end == std::string_view::npos) break;
      start = end + 1;
    }
  }
  return fields;
}

// Python's float() accepts a leading '+', std::from_chars does not.
bool ParseDouble(std::string_view token, double* value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, *value);
  return ec == std::errc() && ptr == end;
}

struct NumericRow {
  std::size_t line = 0;
  std::vector<double> values;
};

// Parses every data line (not blank, not starting with '#') into finite doubles, streaming
// through the bounded reader (line length and total size limits).
StatusOr<std::vector<NumericRow>> ParseNumericRows(BoundedLineReader& reader, char separator) {
  const std::string& path = reader.name();
  std::vector<NumericRow> rows;
  std::string raw;
  while (true) {
    StatusOr<bool> got = reader.Next(&raw);
    if (!got.ok()) return got.status();
    if (!*got) break;
    const std::size_t line_number = reader.line_number();
    const std::string_view line = Trim(raw);
    if (line.empty() || line.front() == '#') continue;
    NumericRow row;
    row.line = line_number;
    const std::vector<std::string_view> fields = SplitFields(line, separator);
    row.values.resize(fields.size());
    for (std::size_t f = 0; f < fields.size(); ++f) {
      if (!ParseDouble(fields[f], &row.values[f])) {
        return Status::ParseError(Where(path, line_number) + "field " + std::to_string(f + 1) +
                                  " (" + QuoteField(fields[f]) + ") is not a number");
      }
      if (!std::isfinite(row.values[f])) {
        return Status::ParseError(Where(path, line_number) + "field " + std::to_string(f + 1) +
                                  " (" + QuoteField(fields[f]) + ") is not finite");
      }
    }
    rows.push_back(std::move(row));
  }
  if (rows.empty()) return Status::ParseError(path + ": no poses (no data lines)");
  return rows;
}

// Stamps, positions and matrix entries beyond this magnitude are rejected: their squares (in
// alignment, distances, statistics) would overflow a double. Quaternion components are exempt
// (they are normalised scale-free).
Status CheckMagnitude(const std::string& path, const NumericRow& row, std::size_t first,
                      std::size_t last) {
  for (std::size_t f = first; f <= last && f < row.values.size(); ++f) {
    if (std::abs(row.values[f]) > kMaxAbsTrajectoryValue) {
      char buffer[32];
      std::snprintf(buffer, sizeof(buffer), "%g", row.values[f]);
      return Status::ParseError(Where(path, row.line) + "field " + std::to_string(f + 1) + " (" +
                                buffer + ") is larger in magnitude than the supported 1e100");
    }
  }
  return Status::Ok();
}

Status CheckFieldCount(const std::string& path, const NumericRow& row, std::size_t expected,
                       const char* layout) {
  if (row.values.size() == expected) return Status::Ok();
  return Status::ParseError(Where(path, row.line) + "expected " + std::to_string(expected) +
                            " values (" + layout + "), got " + std::to_string(row.values.size()));
}

// evo normalises quaternions (transformations.quaternion_matrix); w, x, y, z as read. The
// components are first divided by the largest magnitude, so that ‖q‖² cannot overflow (a
// component above ~1e154) or underflow: q/‖q‖ is then exact for any finite q.
StatusOr<Eigen::Matrix3d> RotationFromQuaternion(const std::string& path, std::size_t line,
                                                 double w, double x, double y, double z) {
  const double largest = std::max({std::abs(w), std::abs(x), std::abs(y), std::abs(z)});
  Eigen::Quaterniond q(w, x, y, z);
  if (largest > 0.0) q.coeffs() /= largest;
  const double scaled_norm = q.norm();  // in [1, 2] unless q = 0
  // ‖q‖² = (largest · scaled_norm)², compared without forming it.
  const double min_norm = std::sqrt(kMinQuaternionSquaredNorm);
  if (!(largest > 0.0) || largest < min_norm / scaled_norm) {
    return Status::ParseError(Where(path, line) +
                              "quaternion has (near) zero norm and cannot be normalised");
  }
  q.coeffs() /= scaled_norm;
  return q.toRotationMatrix();
}

StatusOr<StampedTrajectory> ParseTum(BoundedLineReader& reader) {
  const std::string& path = reader.name();
  StatusOr<std::vector<NumericRow>> rows = ParseNumericRows(reader, ' ');
  if (!rows.ok()) return rows.status();
  StampedTrajectory traj;
  traj.timestamps.reserve(rows->size());
  traj.poses.reserve(rows->size());
  for (const NumericRow& row : *rows) {
    VANTAGE_RETURN_IF_ERROR(CheckFieldCount(path, row, kTumFields, "t tx ty tz qx qy qz qw"));
    VANTAGE_RETURN_IF_ERROR(CheckMagnitude(path, row, 0, 3));
    const std::vector<double>& v = row.values;
    StatusOr<Eigen::Matrix3d> rotation =
        RotationFromQuaternion(path, row.line, v[7], v[4], v[5], v[6]);
    if (!rotation.ok()) return rotation.status();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = *rotation;
    pose.translation() << v[1], v[2], v[3];
    traj.timestamps.push_back(v[0]);
    traj.poses.push_back(pose);
    traj.source_lines.push_back(row.line);
  }
  traj.source = path;
  return traj;
}

StatusOr<StampedTrajectory> ParseKitti(BoundedLineReader& reader) {
  const std::string& path = reader.name();
  StatusOr<std::vector<NumericRow>> rows = ParseNumericRows(reader, ' ');
  if (!rows.ok()) return rows.status();
  StampedTrajectory traj;
  traj.poses.reserve(rows->size());
  for (const NumericRow& row : *rows) {
    VANTAGE_RETURN_IF_ERROR(
        CheckFieldCount(path, row, kKittiFields, "3x4 matrix [R | t], row by row"));
    VANTAGE_RETURN_IF_ERROR(CheckMagnitude(path, row, 0, kKittiFields - 1));
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c)
        pose.matrix()(r, c) = row.values[static_cast<std::size_t>(4 * r + c)];
    }
    traj.poses.push_back(pose);
    traj.source_lines.push_back(row.line);
  }
  traj.source = path;
  return traj;
}

StatusOr<StampedTrajectory> ParseEuroc(BoundedLineReader& reader) {
  const std::string& path = reader.name();
  StatusOr<std::vector<NumericRow>> rows = ParseNumericRows(reader, ',');
  if (!rows.ok()) return rows.status();
  const NumericRow& first = rows->front();
  if (first.values.size() < kEurocPoseFields) {
    return Status::ParseError(Where(path, first.line) + "expected at least " +
                              std::to_string(kEurocPoseFields) +
                              " values (t_ns, px, py, pz, qw, qx, qy, qz, ...), got " +
                              std::to_string(first.values.size()));
  }
  StampedTrajectory traj;
  traj.timestamps.reserve(rows->size());
  traj.poses.reserve(rows->size());
  for (const NumericRow& row : *rows) {
    if (row.values.size() != first.values.size()) {
      return Status::ParseError(
          Where(path, row.line) + "expected " + std::to_string(first.values.size()) +
          " values like the first data row (line " + std::to_string(first.line) + "), got " +
          std::to_string(row.values.size()));
    }
    VANTAGE_RETURN_IF_ERROR(CheckMagnitude(path, row, 0, 3));
    const std::vector<double>& v = row.values;
    StatusOr<Eigen::Matrix3d> rotation =
        RotationFromQuaternion(path, row.line, v[4], v[5], v[6], v[7]);
    if (!rotation.ok()) return rotation.status();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = *rotation;
    pose.translation() << v[1], v[2], v[3];
    // As evo: the nanosecond integer is read as a double, then divided.
    traj.timestamps.push_back(v[0] / kNanosecondsPerSecond);
    traj.poses.push_back(pose);
    traj.source_lines.push_back(row.line);
  }
  traj.source = path;
  return traj;
}

// Shortest representation that reads back to the same double.
void AppendDouble(double value, std::string* out) {
  char buffer[64];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, ec == std::errc() ? ptr : buffer);
}

Status WriteContents(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Status::IoError(path + ": cannot open for writing");
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  out.close();
  if (!out) return Status::IoError(path + ": write error");
  return Status::Ok();
}

Status CheckWritable(const StampedTrajectory& trajectory, bool needs_stamps, const char* format,
                     const std::string& path) {
  if (Status s = trajectory.Validate(); !s.ok()) {
    return Status::InvalidArgument(path + ": cannot write " + format + ": " + s.message());
  }
  if (needs_stamps && !trajectory.IsStamped()) {
    return Status::InvalidArgument(path + ": cannot write " + format +
                                   ": trajectory has no timestamps");
  }
  return Status::Ok();
}

}  // namespace

StatusOr<TrajectoryFormat> ParseTrajectoryFormat(std::string_view name) {
  if (name == "tum") return TrajectoryFormat::kTum;
  if (name == "kitti") return TrajectoryFormat::kKitti;
  if (name == "euroc") return TrajectoryFormat::kEuroc;
  return Status::InvalidArgument("unknown trajectory format '" + std::string(name) +
                                 "' (expected tum, kitti or euroc)");
}

StatusOr<StampedTrajectory> ReadTrajectory(std::istream& in, const std::string& name,
                                           TrajectoryFormat format) {
  BoundedLineReader reader(in, name);
  switch (format) {
    case TrajectoryFormat::kTum:
      return ParseTum(reader);
    case TrajectoryFormat::kKitti:
      return ParseKitti(reader);
    case TrajectoryFormat::kEuroc:
      return ParseEuroc(reader);
  }
  return Status::InvalidArgument("unknown trajectory format");
}

StatusOr<StampedTrajectory> ReadTrajectory(const std::string& path, TrajectoryFormat format) {
  StatusOr<BoundedLineReader> reader =
      BoundedLineReader::Open(path, "trajectory file", InputLimits{}, /*binary=*/true);
  if (!reader.ok()) return reader.status();
  StatusOr<StampedTrajectory> traj = ReadTrajectory(reader->stream(), path, format);
  if (traj.ok() && reader->stream().bad()) return Status::IoError(path + ": read error");
  return traj;
}

StatusOr<StampedTrajectory> ReadTumTrajectory(const std::string& path) {
  return ReadTrajectory(path, TrajectoryFormat::kTum);
}

StatusOr<StampedTrajectory> ReadKittiPoses(const std::string& path) {
  return ReadTrajectory(path, TrajectoryFormat::kKitti);
}

StatusOr<StampedTrajectory> ReadEurocCsv(const std::string& path) {
  return ReadTrajectory(path, TrajectoryFormat::kEuroc);
}

Status WriteTumTrajectory(const std::string& path, const StampedTrajectory& trajectory) {
  VANTAGE_RETURN_IF_ERROR(CheckWritable(trajectory, /*needs_stamps=*/true, "TUM", path));
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const Eigen::Isometry3d& pose = trajectory.poses[i];
    const Eigen::Quaterniond q = QuaternionFromRotation(pose.linear());
    const double values[kTumFields] = {trajectory.timestamps[i],
                                       pose.translation().x(),
                                       pose.translation().y(),
                                       pose.translation().z(),
                                       q.x(),
                                       q.y(),
                                       q.z(),
                                       q.w()};
    for (std::size_t f = 0; f < kTumFields; ++f) {
      if (f > 0) out.push_back(' ');
      AppendDouble(values[f], &out);
    }
    out.push_back('\n');
  }
  return WriteContents(path, out);
}

Status WriteKittiPoses(const std::string& path, const StampedTrajectory& trajectory) {
  VANTAGE_RETURN_IF_ERROR(CheckWritable(trajectory, /*needs_stamps=*/false, "KITTI", path));
  std::string out;
  for (const Eigen::Isometry3d& pose : trajectory.poses) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        if (r > 0 || c > 0) out.push_back(' ');
        AppendDouble(pose.matrix()(r, c), &out);
      }
    }
    out.push_back('\n');
  }
  return WriteContents(path, out);
}

Status WriteEurocCsv(const std::string& path, const StampedTrajectory& trajectory) {
  VANTAGE_RETURN_IF_ERROR(CheckWritable(trajectory, /*needs_stamps=*/true, "EuRoC", path));
  std::string out =
      "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],"
      "q_RS_z []\n";
  // Largest |t| whose nanosecond count fits an int64 (with margin for rounding).
  constexpr double kMaxSeconds = 9.2e9;
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const double t = trajectory.timestamps[i];
    if (std::abs(t) > kMaxSeconds) {
      return Status::InvalidArgument(path + ": timestamp of pose " + std::to_string(i) +
                                     " does not fit integer nanoseconds");
    }
    const std::int64_t ns = std::llround(t * kNanosecondsPerSecond);
    char buffer[32];
    const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), ns);
    out.append(buffer, ec == std::errc() ? ptr : buffer);
    const Eigen::Isometry3d& pose = trajectory.poses[i];
    const Eigen::Quaterniond q = QuaternionFromRotation(pose.linear());
    const double values[kEurocPoseFields - 1] = {pose.translation().x(),
                                                 pose.translation().y(),
                                                 pose.translation().z(),
                                                 q.w(),
                                                 q.x(),
                                                 q.y(),
                                                 q.z()};
    for (const double v : values) {
      out.push_back(',');
      AppendDouble(v, &out);
    }
    out.push_back('\n');
  }
  return WriteContents(path, out);
}

Status WriteTrajectory(const std::string& path, const StampedTrajectory& trajectory,
                       TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kTum:
      return WriteTumTrajectory(path, trajectory);
    case TrajectoryFormat::kKitti:
      return WriteKittiPoses(path, trajectory);
    case TrajectoryFormat::kEuroc:
      return WriteEurocCsv(path, trajectory);
  }
  return Status::InvalidArgument("unknown trajectory format");
}

}  // namespace vantage
