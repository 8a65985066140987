#pragma once
// Bounded, streaming line input for the text readers (TUM / KITTI / EuRoC trajectories, point
// CSV, PLY headers, base trajectories), so that no input file (/dev/zero, a sparse 2 GB file,
// one 20 MB line) can make a reader allocate without bound.
//
// Limits (InputLimits{}; documented in docs/metrics.md and the reader headers):
//  * a line may hold at most kMaxLineBytes = 1 MiB (without its '\n');
//  * a file may hold at most kMaxInputBytes = 256 MiB.
// Crossing either is a kParseError "path:line: ..." naming the limit. Fields quoted in error
// messages are cut to kMaxQuotedBytes (QuoteField), so an error never echoes a huge field.
//
//   StatusOr<BoundedLineReader> r = BoundedLineReader::Open(path, "trajectory file");
//   std::string line;
//   while (true) {
//     StatusOr<bool> got = r->Next(&line);   // false at the end of the file
//     if (!got.ok()) return got.status();
//     if (!*got) break;
//     ... r->line_number() ...
//   }
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <istream>
#include <memory>
#include <string>
#include <string_view>

#include "vantage/common/status.h"

namespace vantage {

inline constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;     // 1 MiB
inline constexpr std::uint64_t kMaxInputBytes = std::uint64_t{1} << 28;  // 256 MiB
inline constexpr std::size_t kMaxQuotedBytes = 48;

struct InputLimits {
  std::size_t max_line_bytes = kMaxLineBytes;
  std::uint64_t max_input_bytes = kMaxInputBytes;
};

// 'field' in single quotes, cut to max_bytes with "...' (N bytes)" when longer; control bytes
// are shown as '?'.
std::string QuoteField(std::string_view field, std::size_t max_bytes = kMaxQuotedBytes);

// Reads lines ('\n'-terminated; a trailing '\r' is removed) from a stream within the limits.
class BoundedLineReader {
 public:
  // Opens a file: kNotFound if missing, kIoError if it is a directory or cannot be opened,
  // kParseError if a regular file is larger than the limit. `what` names the file's role in
  // messages ("trajectory file", "point file").
  static StatusOr<BoundedLineReader> Open(const std::string& path, const std::string& what,
                                          InputLimits limits = {}, bool binary = false);
  // Reads from a caller-owned stream (tests, fuzzers); `name` is used as the path in messages.
  BoundedLineReader(std::istream& in, std::string name, InputLimits limits = {});

  // The next line into *line: true, or false at the end of input; an error if a limit is
  // crossed or the stream fails.
  StatusOr<bool> Next(std::string* line);
  // Reads exactly n raw bytes (binary PLY bodies); counts against the total limit.
  Status ReadBytes(char* out, std::size_t n);

  std::size_t line_number() const { return line_number_; }
  std::uint64_t bytes_read() const { return bytes_read_; }
  const std::string& name() const { return name_; }
  std::istream& stream() { return *in_; }
  // "path:line: "
  std::string Where() const;

 private:
  BoundedLineReader(std::unique_ptr<std::ifstream> file, std::string name, InputLimits limits);
  Status CountBytes(std::uint64_t n);

  std::unique_ptr<std::ifstream> file_;  // owned stream when opened from a path
  std::istream* in_ = nullptr;
  std::string name_;
  InputLimits limits_;
  std::size_t line_number_ = 0;
  std::uint64_t bytes_read_ = 0;
};

}  // namespace vantage
