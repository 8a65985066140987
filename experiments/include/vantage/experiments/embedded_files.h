#pragma once
// The files of configs/ compiled into the binary, so that `vantage run` with no argument
// works from any folder and an installed binary needs no data files.
//
//   std::optional<std::string_view> text = FindEmbeddedFile("configs/defaults.yaml");

#include <optional>
#include <span>
#include <string_view>

namespace vantage {

struct EmbeddedFile {
  std::string_view path;  // relative to the source tree, e.g. "configs/defaults.yaml"
  std::string_view text;
};

std::span<const EmbeddedFile> EmbeddedFiles();

inline std::optional<std::string_view> FindEmbeddedFile(std::string_view path) {
  for (const EmbeddedFile& f : EmbeddedFiles()) {
    if (f.path == path) return f.text;
  }
  return std::nullopt;
}

}  // namespace vantage
