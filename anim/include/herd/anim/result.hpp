#pragma once
// Errors as values (C++20 has no std::expected): bad data and failed I/O come back as a
// Result whose Error names the file, the field and the reason in one line.

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace herd {

/// What went wrong, as one line: "FILE: FIELD: reason" (parts that do not apply are left out).
struct Error {
  std::string message;
};

/// Either a T or an Error.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Result(Error error) : state_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool has_value() const { return state_.index() == 0; }
  explicit operator bool() const { return has_value(); }

  T& value() & {
    assert(has_value() && "Result::value() on an error");
    return std::get<0>(state_);
  }
  const T& value() const& {
    assert(has_value() && "Result::value() on an error");
    return std::get<0>(state_);
  }
  T&& value() && {
    assert(has_value() && "Result::value() on an error");
    return std::get<0>(std::move(state_));
  }
  [[nodiscard]] const Error& error() const {
    assert(!has_value() && "Result::error() on a value");
    return std::get<1>(state_);
  }

  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

 private:
  std::variant<T, Error> state_;
};

/// Result of an operation that produces nothing but can fail.
struct Ok {};
using Status = Result<Ok>;

}  // namespace herd
