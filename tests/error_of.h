// The message of the wbmo::Error a call throws, for tests of error messages.
#pragma once

#include <functional>
#include <string>

#include "wbmo/common/error.h"

namespace wbmo {

// f's wbmo::Error message, or "no error" when f returns normally.
inline std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace wbmo
