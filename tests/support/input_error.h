// Test support: the InputError a piece of code throws.
#pragma once

#include <gtest/gtest.h>

#include <functional>

#include "etalon/core/error.h"

namespace etalon::test {

// The InputError that f throws; a test failure (and an empty error) when it throws none.
inline InputError ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError thrown";
  return InputError("", "", "");
}

}  // namespace etalon::test
