#pragma once
// The JSON Pointers an error's violations point at, in order.

#include <string>
#include <vector>

#include "selp/common/error.h"

namespace selp::testing {

inline std::vector<std::string> Pointers(const Error& e) {
  std::vector<std::string> out;
  for (const Violation& v : e.violations) out.push_back(v.pointer);
  return out;
}

}  // namespace selp::testing
