#pragma once
// Readers and writers for the trajectory formats evo reads.
//
//  * TUM:   one pose per line `t tx ty tz qx qy qz qw` (seconds, quaternion w LAST), fields
//           separated by spaces or tabs; lines starting with `#` are comments.
//  * KITTI: one pose per line, the 12 entries of the 3×4 matrix [R | t] row by row; no stamps.
//  * EuRoC: ground-truth CSV `t_ns, px, py, pz, qw, qx, qy, qz[, ...]` (nanosecond stamps,
//           quaternion w FIRST); `#` header; extra columns (velocities, biases) are ignored but
//           every row must have the same number of numeric fields (≥ 8).
//
// Conventions (evo v1.36 file_interface + transformations.quaternion_matrix):
//  * Quaternions are normalised (q / ‖q‖) before conversion to a rotation matrix. A quaternion
//    with ‖q‖² < 4·ε (evo silently turns it into the identity) is rejected instead.
//  * EuRoC stamps are parsed as a double and divided by 1e9, exactly as evo does, so the
//    seconds are evo's (≈ 0.24 µs resolution at 2014 epochs).
//  * Non-finite values (nan, inf) are rejected. Blank lines are skipped. Duplicate or unsorted
//    stamps are kept (evo keeps them; association handles them).
//  * Quaternions are divided by their largest component before normalisation, so any finite
//    quaternion (even with components near 1e308, whose ‖q‖² overflows) gives its rotation.
//  * Stamps, positions and KITTI matrix entries with |value| > 1e100 are rejected (file:line):
//    their squares in alignment and statistics would overflow.
//  * Input is streamed through vantage/io/bounded_input.h: a line may hold at most 1 MiB and a
//    file at most 256 MiB (kMaxLineBytes, kMaxInputBytes); fields quoted in messages are cut.
//  * Every pose remembers its file and line (StampedTrajectory::source, source_lines), so
//    later errors (a non-finite APE error) name file:line.
//  * Every malformed line is a kParseError whose message is "path:line: what"; a missing or
//    unreadable file is kNotFound / kIoError naming the path.
//
// Writers print every double in its shortest round-trip form (std::to_chars), so
// Read(Write(t)) reproduces stamps and translations bit for bit and rotations to ~1e-16.
// TUM/EuRoC writers output the quaternion of the rotation block with w ≥ 0. The EuRoC writer
// writes the 8 pose columns only, stamps as integer nanoseconds (round(t·1e9)).
//
//   StatusOr<StampedTrajectory> gt = ReadTrajectory("gt.csv", TrajectoryFormat::kEuroc);
//   if (!gt.ok()) { std::cerr << gt.status().message() << "\n"; return 1; }

#include <array>
#include <istream>
#include <string>
#include <string_view>

#include "vantage/common/enum_names.h"
#include "vantage/common/status.h"
#include "vantage/metrics/trajectory.h"

namespace vantage {

enum class TrajectoryFormat { kTum, kKitti, kEuroc };

// "tum", "kitti", "euroc" (evo's subcommand names).
StatusOr<TrajectoryFormat> ParseTrajectoryFormat(std::string_view name);
constexpr std::array<EnumName<TrajectoryFormat>, 3> EnumNames(TrajectoryFormat) {
  return {{{TrajectoryFormat::kTum, "tum"},
           {TrajectoryFormat::kKitti, "kitti"},
           {TrajectoryFormat::kEuroc, "euroc"}}};
}

StatusOr<StampedTrajectory> ReadTumTrajectory(const std::string& path);
StatusOr<StampedTrajectory> ReadKittiPoses(const std::string& path);
StatusOr<StampedTrajectory> ReadEurocCsv(const std::string& path);
StatusOr<StampedTrajectory> ReadTrajectory(const std::string& path, TrajectoryFormat format);
// The same from a stream (fuzzers, tests); `name` stands for the path in messages.
StatusOr<StampedTrajectory> ReadTrajectory(std::istream& in, const std::string& name,
                                           TrajectoryFormat format);

// Writers require a valid trajectory; TUM and EuRoC also require stamps.
Status WriteTumTrajectory(const std::string& path, const StampedTrajectory& trajectory);
Status WriteKittiPoses(const std::string& path, const StampedTrajectory& trajectory);
Status WriteEurocCsv(const std::string& path, const StampedTrajectory& trajectory);
Status WriteTrajectory(const std::string& path, const StampedTrajectory& trajectory,
                       TrajectoryFormat format);

}  // namespace vantage
