#pragma once
// Test helper: the message of the error a piece of code throws.

#include <functional>
#include <string>

namespace test_support {

/// what() of the ErrorType that `f` throws; empty when `f` throws nothing.
/// Other exception types propagate, so a wrong kind of failure fails the test.
template <typename ErrorType>
std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ErrorType& e) {
    return e.what();
  }
  return "";
}

}  // namespace test_support
