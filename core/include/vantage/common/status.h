#pragma once
// Status and StatusOr<T>: how vantage reports failure.
//
// Numeric or input failure is a value, never exit() or an uncaught throw across a module
// boundary. A Status carries a code and a message that names what was wrong (the file and
// line of a malformed record, the config key, the offending value).
//
//   vantage::StatusOr<Trajectory> t = ReadTum("est.txt");
//   if (!t.ok()) { std::cerr << t.status().ToString() << "\n"; return 1; }
//   use(*t);

#include <array>
#include <cassert>
#include <optional>
#include <string>
#include <utility>
#include <variant>

#include "vantage/common/enum_names.h"

namespace vantage {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,     // bad value passed by the caller (resolution <= 0, NaN point, ...)
  kNotFound,            // unknown id, missing key, missing file
  kAlreadyExists,       // duplicate id
  kParseError,          // malformed input file (message names file and line)
  kIoError,             // cannot open / write a file
  kNumericalFailure,    // singular system, non-finite result, solver breakdown
  kFailedPrecondition,  // operation not valid in the current state
  kInternal,            // a bug: an invariant did not hold
};

constexpr std::array<EnumName<StatusCode>, 9> EnumNames(StatusCode) {
  return {{{StatusCode::kOk, "OK"},
           {StatusCode::kInvalidArgument, "INVALID_ARGUMENT"},
           {StatusCode::kNotFound, "NOT_FOUND"},
           {StatusCode::kAlreadyExists, "ALREADY_EXISTS"},
           {StatusCode::kParseError, "PARSE_ERROR"},
           {StatusCode::kIoError, "IO_ERROR"},
           {StatusCode::kNumericalFailure, "NUMERICAL_FAILURE"},
           {StatusCode::kFailedPrecondition, "FAILED_PRECONDITION"},
           {StatusCode::kInternal, "INTERNAL"}}};
}

class [[nodiscard]] Status {
 public:
  Status() = default;  // OK
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return {}; }
  static Status InvalidArgument(std::string m) {
    return {StatusCode::kInvalidArgument, std::move(m)};
  }
  static Status NotFound(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
  static Status AlreadyExists(std::string m) { return {StatusCode::kAlreadyExists, std::move(m)}; }
  static Status ParseError(std::string m) { return {StatusCode::kParseError, std::move(m)}; }
  static Status IoError(std::string m) { return {StatusCode::kIoError, std::move(m)}; }
  static Status NumericalFailure(std::string m) {
    return {StatusCode::kNumericalFailure, std::move(m)};
  }
  static Status FailedPrecondition(std::string m) {
    return {StatusCode::kFailedPrecondition, std::move(m)};
  }
  static Status Internal(std::string m) { return {StatusCode::kInternal, std::move(m)}; }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "INVALID_ARGUMENT: resolution must be > 0 (got -1)"; "OK" when ok.
  std::string ToString() const;

  friend bool operator==(const Status& a, const Status& b) {
    return a.code_ == b.code_ && a.message_ == b.message_;
  }

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

// Either a value or a non-OK Status.
template <typename T>
class [[nodiscard]] StatusOr {
 public:
  StatusOr(T value) : value_(std::move(value)) {}         // NOLINT: implicit by design
  StatusOr(Status status) : status_(std::move(status)) {  // NOLINT
    if (status_.ok()) status_ = Status::Internal("StatusOr constructed from an OK status");
  }

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }

  T& value() & {
    assert(ok());
    return *value_;
  }
  const T& value() const& {
    assert(ok());
    return *value_;
  }
  // By value on rvalues, so `for (auto& x : *MakeStatusOrVector())` cannot dangle.
  T value() && {
    assert(ok());
    return std::move(*value_);
  }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T operator*() && { return std::move(*this).value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

 private:
  std::optional<T> value_;
  Status status_;  // OK iff value_ holds a value
};

}  // namespace vantage

// Propagate a non-OK Status from an expression returning Status.
#define VANTAGE_RETURN_IF_ERROR(expr)                  \
  do {                                                 \
    ::vantage::Status vantage_status_ = (expr);        \
    if (!vantage_status_.ok()) return vantage_status_; \
  } while (false)
