#include "vantage/io/point_file.h"

#include "vantage/io/bounded_input.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace vantage {
namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string Where(const std::string& path, long line) {
  return path + ":" + std::to_string(line) + ": ";
}

// Splits on commas and whitespace.
std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',' || std::isspace(static_cast<unsigned char>(c))) {
      if (!cur.empty()) out.push_back(cur);
      if (c == ',' && cur.empty() && !out.empty()) out.push_back("");  // empty field ",,"
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

bool ParseDouble(const std::string& s, double* v) {
  const char* end = s.data() + s.size();
  auto r = std::from_chars(s.data(), end, *v);
  return r.ec == std::errc() && r.ptr == end;
}

bool ParseId(const std::string& s, std::uint64_t* v) {
  const char* end = s.data() + s.size();
  auto r = std::from_chars(s.data(), end, *v);
  return r.ec == std::errc() && r.ptr == end;
}

// A header line names its columns: every field starts with a letter or '_' (`x,y,z,id`).
// `1;2;3` is not a header (it is a malformed record).
bool IsHeader(const std::vector<std::string>& fields) {
  if (fields.empty()) return false;
  for (const std::string& f : fields) {
    if (f.empty()) return false;
    const unsigned char c = static_cast<unsigned char>(f.front());
    if (!std::isalpha(c) && c != '_') return false;
  }
  return true;
}

StatusOr<std::vector<MapPoint>> ReadPointCsvFrom(BoundedLineReader& reader) {
  const std::string& path = reader.name();
  std::vector<MapPoint> points;
  std::set<std::uint64_t> ids;
  bool has_id_column = false;
  bool first_line = true;    // the only line that may be a header
  bool first_record = true;  // the first data line fixes whether there is an id column
  std::string line;
  while (true) {
    StatusOr<bool> got = reader.Next(&line);
    if (!got.ok()) return got.status();
    if (!*got) break;
    const long line_no = static_cast<long>(reader.line_number());
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string> f = Fields(line);
    const bool header = first_line && IsHeader(f);
    first_line = false;
    if (header) continue;
    if (f.size() != 3 && f.size() != 4) {
      return Status::ParseError(Where(path, line_no) + "expected 3 or 4 fields (x,y,z[,id]), got " +
                                std::to_string(f.size()) +
                                " (fields are separated by commas or whitespace)");
    }
    if (first_record) has_id_column = f.size() == 4;
    first_record = false;
    if ((f.size() == 4) != has_id_column) {
      return Status::ParseError(Where(path, line_no) +
                                "inconsistent number of fields (id column present on some lines)");
    }
    MapPoint p;
    for (int k = 0; k < 3; ++k) {
      if (!ParseDouble(f[static_cast<size_t>(k)], &p.position[k]) ||
          !std::isfinite(p.position[k])) {
        return Status::ParseError(Where(path, line_no) + "field " + std::to_string(k + 1) + " " +
                                  QuoteField(f[static_cast<size_t>(k)]) +
                                  " is not a finite number");
      }
    }
    if (has_id_column) {
      if (!ParseId(f[3], &p.id)) {
        return Status::ParseError(Where(path, line_no) + "id '" + f[3] +
                                  "' is not a non-negative integer");
      }
    } else {
      p.id = points.size();
    }
    if (!ids.insert(p.id).second) {
      return Status::ParseError(Where(path, line_no) + "duplicate point id " +
                                std::to_string(p.id));
    }
    points.push_back(p);
  }
  return points;
}

StatusOr<std::vector<MapPoint>> ReadPointPlyFrom(BoundedLineReader& reader) {
  const std::string& path = reader.name();
  std::string line;
  long line_no = 0;
  Status read_error = Status::Ok();
  auto next_line = [&]() -> bool {
    StatusOr<bool> got = reader.Next(&line);
    if (!got.ok()) {
      read_error = got.status();
      return false;
    }
    line_no = static_cast<long>(reader.line_number());
    return *got;
  };
  if (!next_line() || line != "ply") {
    VANTAGE_RETURN_IF_ERROR(read_error);
    return Status::ParseError(Where(path, 1) + "not a PLY file (first line must be 'ply')");
  }
  enum class Format { kNone, kAscii, kBinaryLe } format = Format::kNone;
  struct Property {
    std::string name;
    int bytes = 0;
    bool is_float = false;
  };
  std::vector<Property> vertex_props;
  long num_vertices = -1;
  bool in_vertex = false;
  bool vertex_seen = false;
  while (true) {
    if (!next_line()) {
      VANTAGE_RETURN_IF_ERROR(read_error);
      return Status::ParseError(Where(path, line_no) + "missing 'end_header'");
    }
    std::istringstream ss(line);
    std::string word;
    ss >> word;
    if (word == "end_header") break;
    if (word == "comment" || word == "obj_info" || word.empty()) continue;
    if (word == "format") {
      std::string f;
      ss >> f;
      if (f == "ascii") {
        format = Format::kAscii;
      } else if (f == "binary_little_endian") {
        format = Format::kBinaryLe;
      } else {
        return Status::ParseError(Where(path, line_no) + "unsupported PLY format " + QuoteField(f));
      }
    } else if (word == "element") {
      std::string name;
      long count = -1;
      ss >> name >> count;
      if (!ss || count < 0)
        return Status::ParseError(Where(path, line_no) + "malformed element line");
      in_vertex = name == "vertex";
      if (in_vertex) {
        if (vertex_seen) return Status::ParseError(Where(path, line_no) + "second vertex element");
        vertex_seen = true;
        num_vertices = count;
      } else if (!vertex_seen) {
        return Status::ParseError(Where(path, line_no) +
                                  "elements before 'vertex' are not supported");
      }
    } else if (word == "property") {
      if (!in_vertex) continue;
      std::string type, name;
      ss >> type >> name;
      if (type == "list") {
        return Status::ParseError(Where(path, line_no) + "list property in vertex element");
      }
      static const struct {
        const char* names[2];
        int bytes;
        bool is_float;
      } kTypes[] = {{{"char", "int8"}, 1, false},    {{"uchar", "uint8"}, 1, false},
                    {{"short", "int16"}, 2, false},  {{"ushort", "uint16"}, 2, false},
                    {{"int", "int32"}, 4, false},    {{"uint", "uint32"}, 4, false},
                    {{"float", "float32"}, 4, true}, {{"double", "float64"}, 8, true}};
      Property p;
      p.name = name;
      for (const auto& t : kTypes) {
        if (type == t.names[0] || type == t.names[1]) {
          p.bytes = t.bytes;
          p.is_float = t.is_float;
        }
      }
      if (p.bytes == 0) {
        return Status::ParseError(Where(path, line_no) + "unknown property type " + QuoteField(type));
      }
      vertex_props.push_back(p);
    } else {
      return Status::ParseError(Where(path, line_no) + "unexpected header line " + QuoteField(line));
    }
  }
  if (format == Format::kNone) return Status::ParseError(path + ": PLY header has no format line");
  if (!vertex_seen) return Status::ParseError(path + ": PLY file has no vertex element");
  int xyz[3] = {-1, -1, -1};
  for (size_t i = 0; i < vertex_props.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (vertex_props[i].name == std::string(1, static_cast<char>('x' + k))) {
        if (!vertex_props[i].is_float) {
          return Status::ParseError(path + ": vertex property " + vertex_props[i].name +
                                    " must be float or double");
        }
        xyz[k] = static_cast<int>(i);
      }
    }
  }
  if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) {
    return Status::ParseError(path + ": vertex element lacks x, y or z");
  }
  // Every vertex takes at least this many bytes (binary: the property sizes; ASCII: one
  // character and one separator per value), so a count the input limit cannot hold is an
  // error before anything is allocated.
  long min_vertex_bytes = 0;
  for (const Property& prop : vertex_props) {
    min_vertex_bytes += format == Format::kAscii ? 2 : prop.bytes;
  }
  if (num_vertices > static_cast<long>(kMaxInputBytes) / std::max(1L, min_vertex_bytes)) {
    return Status::ParseError(path + ": PLY header declares " + std::to_string(num_vertices) +
                              " vertices, more than a file within the " +
                              std::to_string(kMaxInputBytes) + "-byte limit can hold");
  }
  std::vector<MapPoint> points;
  points.reserve(static_cast<size_t>(std::min<long>(num_vertices, 1L << 16)));
  for (long v = 0; v < num_vertices; ++v) {
    MapPoint p;
    p.id = static_cast<std::uint64_t>(v);
    if (format == Format::kAscii) {
      if (!next_line()) {
        VANTAGE_RETURN_IF_ERROR(read_error);
        return Status::ParseError(Where(path, line_no) + "file ends after " + std::to_string(v) +
                                  " of " + std::to_string(num_vertices) + " vertices");
      }
      const std::vector<std::string> f = Fields(line);
      if (f.size() != vertex_props.size()) {
        return Status::ParseError(Where(path, line_no) + "vertex has " + std::to_string(f.size()) +
                                  " values, header declares " +
                                  std::to_string(vertex_props.size()));
      }
      for (int k = 0; k < 3; ++k) {
        if (!ParseDouble(f[static_cast<size_t>(xyz[k])], &p.position[k]) ||
            !std::isfinite(p.position[k])) {
          return Status::ParseError(Where(path, line_no) + "coordinate " +
                                    QuoteField(f[static_cast<size_t>(xyz[k])]) +
                                    " is not a finite number");
        }
      }
    } else {
      static_assert(std::endian::native == std::endian::little,
                    "binary PLY reading assumes a little-endian host");
      for (size_t i = 0; i < vertex_props.size(); ++i) {
        char buf[8];
        if (!reader.ReadBytes(buf, static_cast<std::size_t>(vertex_props[i].bytes)).ok()) {
          return Status::ParseError(path + ": binary vertex " + std::to_string(v) +
                                    " is truncated (file ends after " + std::to_string(v) + " of " +
                                    std::to_string(num_vertices) + " vertices)");
        }
        for (int k = 0; k < 3; ++k) {
          if (static_cast<int>(i) != xyz[k]) continue;
          if (vertex_props[i].bytes == 4) {
            float f;
            std::memcpy(&f, buf, 4);
            p.position[k] = f;
          } else {
            std::memcpy(&p.position[k], buf, 8);
          }
        }
      }
      if (!p.position.allFinite()) {
        return Status::ParseError(path + ": binary vertex " + std::to_string(v) +
                                  " has a non-finite coordinate");
      }
    }
    points.push_back(p);
  }
  return points;
}

// The point and base-trajectory readers report a missing file as kIoError (their contract
// since before the bounded reader, which says kNotFound).
StatusOr<BoundedLineReader> OpenPointFile(const std::string& path, bool binary) {
  StatusOr<BoundedLineReader> reader =
      BoundedLineReader::Open(path, "point file", InputLimits{}, binary);
  if (!reader.ok() && reader.status().code() == StatusCode::kNotFound) {
    return Status::IoError(reader.status().message());
  }
  return reader;
}

}  // namespace

StatusOr<std::vector<MapPoint>> ReadPointCsv(std::istream& in, const std::string& name) {
  BoundedLineReader reader(in, name);
  return ReadPointCsvFrom(reader);
}

StatusOr<std::vector<MapPoint>> ReadPointPly(std::istream& in, const std::string& name) {
  BoundedLineReader reader(in, name);
  return ReadPointPlyFrom(reader);
}

StatusOr<std::vector<MapPoint>> ReadPointCsv(const std::string& path) {
  StatusOr<BoundedLineReader> reader = OpenPointFile(path, /*binary=*/false);
  if (!reader.ok()) return reader.status();
  return ReadPointCsvFrom(*reader);
}

StatusOr<std::vector<MapPoint>> ReadPointPly(const std::string& path) {
  StatusOr<BoundedLineReader> reader = OpenPointFile(path, /*binary=*/true);
  if (!reader.ok()) return reader.status();
  return ReadPointPlyFrom(*reader);
}

StatusOr<std::vector<MapPoint>> ReadPointFile(const std::string& path) {
  const std::string lower = Lower(path);
  auto ends_with = [&lower](const std::string& suffix) {
    return lower.size() >= suffix.size() &&
           lower.compare(lower.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends_with(".ply")) return ReadPointPly(path);
  if (ends_with(".csv") || ends_with(".txt")) return ReadPointCsv(path);
  return Status::InvalidArgument(path + ": unknown point-file extension (use .csv, .txt or .ply)");
}

Status WritePointCsv(const std::string& path, const std::vector<MapPoint>& points) {
  std::ofstream out(path);
  if (!out) return Status::IoError(path + ": cannot open for writing");
  out << "x,y,z,id\n";
  char buf[128];
  for (const MapPoint& p : points) {
    std::snprintf(buf, sizeof(buf), "%.17g,%.17g,%.17g,%llu\n", p.position.x(), p.position.y(),
                  p.position.z(), static_cast<unsigned long long>(p.id));
    out << buf;
  }
  if (!out) return Status::IoError(path + ": write failed");
  return Status::Ok();
}

}  // namespace vantage
