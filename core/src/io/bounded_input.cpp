#include "vantage/io/bounded_input.h"

#include <filesystem>
#include <system_error>

namespace vantage {

std::string QuoteField(std::string_view field, std::size_t max_bytes) {
  std::string out = "'";
  const std::size_t shown = field.size() > max_bytes ? max_bytes : field.size();
  for (std::size_t i = 0; i < shown; ++i) {
    const unsigned char c = static_cast<unsigned char>(field[i]);
    out += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
  }
  if (field.size() > max_bytes) {
    out += "...' (" + std::to_string(field.size()) + " bytes)";
  } else {
    out += "'";
  }
  return out;
}

StatusOr<BoundedLineReader> BoundedLineReader::Open(const std::string& path,
                                                    const std::string& what, InputLimits limits,
                                                    bool binary) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) return Status::NotFound(path + ": no such file");
  if (std::filesystem::is_directory(st)) {
    return Status::IoError(path + ": is a directory, not a " + what);
  }
  if (std::filesystem::is_regular_file(st)) {
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (!ec && size > limits.max_input_bytes) {
      return Status::ParseError(path + ": " + what + " is " + std::to_string(size) +
                                " bytes, more than the limit of " +
                                std::to_string(limits.max_input_bytes) + " bytes");
    }
  }
  auto file = std::make_unique<std::ifstream>(
      path, binary ? std::ios::in | std::ios::binary : std::ios::in);
  if (!*file) return Status::IoError(path + ": cannot open " + what + " for reading");
  return BoundedLineReader(std::move(file), path, limits);
}

BoundedLineReader::BoundedLineReader(std::istream& in, std::string name, InputLimits limits)
    : in_(&in), name_(std::move(name)), limits_(limits) {}

BoundedLineReader::BoundedLineReader(std::unique_ptr<std::ifstream> file, std::string name,
                                     InputLimits limits)
    : file_(std::move(file)), in_(file_.get()), name_(std::move(name)), limits_(limits) {}

std::string BoundedLineReader::Where() const {
  return name_ + ":" + std::to_string(line_number_) + ": ";
}

Status BoundedLineReader::CountBytes(std::uint64_t n) {
  bytes_read_ += n;
  if (bytes_read_ > limits_.max_input_bytes) {
    return Status::ParseError(Where() + "input is longer than the limit of " +
                              std::to_string(limits_.max_input_bytes) + " bytes");
  }
  return Status::Ok();
}

StatusOr<bool> BoundedLineReader::Next(std::string* line) {
  line->clear();
  std::streambuf* buf = in_->rdbuf();
  if (buf == nullptr || !*in_) return false;
  bool any = false;
  while (true) {
    const std::streambuf::int_type c = buf->sbumpc();
    if (std::streambuf::traits_type::eq_int_type(c, std::streambuf::traits_type::eof())) {
      in_->setstate(std::ios::eofbit);
      if (!any) return false;
      break;
    }
    if (!any) {
      any = true;
      ++line_number_;
    }
    VANTAGE_RETURN_IF_ERROR(CountBytes(1));
    const char ch = std::streambuf::traits_type::to_char_type(c);
    if (ch == '\n') break;
    if (line->size() >= limits_.max_line_bytes) {
      return Status::ParseError(Where() + "line is longer than the limit of " +
                                std::to_string(limits_.max_line_bytes) + " bytes");
    }
    line->push_back(ch);
  }
  if (!line->empty() && line->back() == '\r') line->pop_back();
  return true;
}

Status BoundedLineReader::ReadBytes(char* out, std::size_t n) {
  VANTAGE_RETURN_IF_ERROR(CountBytes(n));
  if (!in_->read(out, static_cast<std::streamsize>(n))) {
    return Status::ParseError(name_ + ": unexpected end of file");
  }
  return Status::Ok();
}

}  // namespace vantage
