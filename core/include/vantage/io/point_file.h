#pragma once
// Point files: SLAM map points for offline planning (`vantage plan --map POINTS`).
//
// Formats (chosen by extension, case-insensitive):
//  * .csv / .txt: one point per line, `x,y,z[,id]` (commas and/or whitespace separate fields).
//    An optional first header line whose fields all start with a letter or '_' (e.g.
//    `x,y,z,id`) is skipped (`1;2;3` is not a header but a malformed record); empty lines and lines starting with '#' are ignored. Without an id column the
//    points get ids 0, 1, 2, ... in file order. Ids must be unique.
//  * .ply: `format ascii 1.0` or `format binary_little_endian 1.0`; the `vertex` element must
//    have float/double (or float32/float64) properties x, y, z; other vertex properties are
//    skipped; elements after `vertex` are ignored. Ids are the vertex indices.
// Limits (vantage/io/bounded_input.h): lines of at most 1 MiB, files of at most 256 MiB; a
// PLY vertex count that such a file cannot hold is rejected before allocating. A directory is
// an error, not an empty map.
// Every error names the file and, for malformed records, the line (ASCII) or vertex (binary).
//
// Usage:
//   auto points = vantage::ReadPointFile("map.csv");
//   if (!points.ok()) { std::cerr << points.status().ToString() << "\n"; return 1; }
//   for (const auto& p : *points) map.Insert(p.id, p.position);

#include <Eigen/Core>
#include <cstdint>
#include <istream>
#include <string>
#include <vector>

#include "vantage/common/status.h"

namespace vantage {

struct MapPoint {
  std::uint64_t id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

StatusOr<std::vector<MapPoint>> ReadPointFile(const std::string& path);
StatusOr<std::vector<MapPoint>> ReadPointCsv(const std::string& path);
StatusOr<std::vector<MapPoint>> ReadPointPly(const std::string& path);
// The same from a stream (fuzzers, tests); `name` stands for the path in messages.
StatusOr<std::vector<MapPoint>> ReadPointCsv(std::istream& in, const std::string& name);
StatusOr<std::vector<MapPoint>> ReadPointPly(std::istream& in, const std::string& name);

// Writes `x,y,z,id` with a header line (round-trips through ReadPointCsv).
Status WritePointCsv(const std::string& path, const std::vector<MapPoint>& points);

}  // namespace vantage
