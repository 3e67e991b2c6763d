// Status and StatusOr: error results for I/O and validation boundaries (LevelDB style).
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace dpw {

// The outcome of an operation: ok, or an error code with a one-line message.
// Value type; thread-compatible.
class [[nodiscard]] Status {
 public:
  enum class Code { kOk = 0, kInvalidArgument, kNotFound, kIoError, kCorruption, kInternal };

  // Returns the ok status.
  Status() = default;
  // Returns ok.
  static Status Ok() { return Status(); }
  // Returns an invalid-argument error (bad user input) with `msg`.
  static Status InvalidArgument(std::string msg) { return {Code::kInvalidArgument, std::move(msg)}; }
  // Returns a not-found error with `msg`.
  static Status NotFound(std::string msg) { return {Code::kNotFound, std::move(msg)}; }
  // Returns an I/O error with `msg`.
  static Status IoError(std::string msg) { return {Code::kIoError, std::move(msg)}; }
  // Returns a corruption error (foreign or damaged data) with `msg`.
  static Status Corruption(std::string msg) { return {Code::kCorruption, std::move(msg)}; }
  // Returns an internal error (a broken invariant) with `msg`.
  static Status Internal(std::string msg) { return {Code::kInternal, std::move(msg)}; }

  // Returns true iff this is the ok status.
  bool ok() const { return code_ == Code::kOk; }
  // Returns the error code.
  Code code() const { return code_; }
  // Returns the message; empty when ok.
  const std::string& message() const { return message_; }

 private:
  Status(Code code, std::string msg) : code_(code), message_(std::move(msg)) {}
  Code code_ = Code::kOk;
  std::string message_;
};

// Either a value of type T or a non-ok Status. Value type; thread-compatible.
template <typename T>
class [[nodiscard]] StatusOr {
 public:
  // Holds `value`.
  StatusOr(T value) : v_(std::move(value)) {}  // NOLINT(runtime/explicit)
  // Holds the error `status`; `status` must not be ok.
  StatusOr(Status status) : v_(std::move(status)) {  // NOLINT(runtime/explicit)
    assert(!std::get<Status>(v_).ok());
  }

  // Returns true iff a value is held.
  bool ok() const { return std::holds_alternative<T>(v_); }
  // Returns the error, or ok when a value is held.
  Status status() const { return ok() ? Status::Ok() : std::get<Status>(v_); }
  // Returns the value; requires ok().
  const T& value() const& { return std::get<T>(v_); }
  // Returns the value; requires ok().
  T& value() & { return std::get<T>(v_); }
  // Moves the value out; requires ok().
  T&& value() && { return std::get<T>(std::move(v_)); }
  // Returns the value; requires ok().
  const T& operator*() const& { return value(); }
  // Returns a pointer to the value; requires ok().
  const T* operator->() const { return &value(); }

 private:
  std::variant<T, Status> v_;
};

}  // namespace dpw
