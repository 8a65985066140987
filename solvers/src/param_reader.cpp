#include "param_reader.h"

#include <charconv>
#include <cmath>

namespace vantage::internal {

const std::string* ParamReader::Find(const std::string& key) {
  known_keys_.insert(key);
  const auto it = params_.find(key);
  return it == params_.end() ? nullptr : &it->second;
}

Status ParamReader::Malformed(const std::string& key, const std::string& value,
                              const char* expected) const {
  return Status::InvalidArgument("solver '" + solver_name_ + "': parameter '" + key + "' = '" +
                                 value + "' is not " + expected);
}

Status ParamReader::Invalid(const std::string& message) const {
  return Status::InvalidArgument("solver '" + solver_name_ + "': " + message);
}

Status ParamReader::Read(const std::string& key, double* out) {
  const std::string* v = Find(key);
  if (v == nullptr) return Status::Ok();
  double parsed = 0.0;
  const char* end = v->data() + v->size();
  const auto [ptr, ec] = std::from_chars(v->data(), end, parsed);
  if (v->empty() || ec != std::errc() || ptr != end || !std::isfinite(parsed)) {
    return Malformed(key, *v, "a finite number");
  }
  *out = parsed;
  return Status::Ok();
}

Status ParamReader::Read(const std::string& key, int* out) {
  const std::string* v = Find(key);
  if (v == nullptr) return Status::Ok();
  int parsed = 0;
  const char* end = v->data() + v->size();
  const auto [ptr, ec] = std::from_chars(v->data(), end, parsed);
  if (v->empty() || ec != std::errc() || ptr != end) return Malformed(key, *v, "an integer");
  *out = parsed;
  return Status::Ok();
}

Status ParamReader::Read(const std::string& key, std::uint64_t* out) {
  const std::string* v = Find(key);
  if (v == nullptr) return Status::Ok();
  std::uint64_t parsed = 0;
  const char* end = v->data() + v->size();
  const auto [ptr, ec] = std::from_chars(v->data(), end, parsed);
  if (v->empty() || ec != std::errc() || ptr != end) {
    return Malformed(key, *v, "a non-negative integer");
  }
  *out = parsed;
  return Status::Ok();
}

Status ParamReader::Read(const std::string& key, bool* out) {
  const std::string* v = Find(key);
  if (v == nullptr) return Status::Ok();
  if (*v == "true" || *v == "1") {
    *out = true;
  } else if (*v == "false" || *v == "0") {
    *out = false;
  } else {
    return Malformed(key, *v, "a boolean (true/false/1/0)");
  }
  return Status::Ok();
}

Status ParamReader::ReadChoice(const std::string& key, const std::vector<std::string>& allowed,
                               std::string* out) {
  const std::string* v = Find(key);
  if (v == nullptr) return Status::Ok();
  for (const std::string& a : allowed) {
    if (*v == a) {
      *out = a;
      return Status::Ok();
    }
  }
  std::string list;
  for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
  return Status::InvalidArgument("solver '" + solver_name_ + "': parameter '" + key + "' = '" +
                                 *v + "' is not one of: " + list);
}

Status ParamReader::Finish() const {
  for (const auto& [key, value] : params_) {
    if (known_keys_.count(key) == 0) {
      std::string list;
      for (const std::string& k : known_keys_) list += (list.empty() ? "" : ", ") + k;
      return Status::InvalidArgument("solver '" + solver_name_ + "': unknown parameter '" + key +
                                     "' (valid: " + list + ")");
    }
  }
  return Status::Ok();
}

}  // namespace vantage::internal
