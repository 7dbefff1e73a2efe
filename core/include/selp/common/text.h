/// @file
/// Small text helpers every layer uses: ASCII case folding (HTTP names,
/// media types, URL schemes) and the one JSON dump for text that leaves
/// the process.
#pragma once

#include <algorithm>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace selp {

/// `text` with ASCII letters lower-cased; other bytes unchanged.
inline std::string ToLowerAscii(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

/// Case-insensitive comparison of ASCII letters.
inline bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           const auto fold = [](char c) {
             return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c;
           };
           return fold(x) == fold(y);
         });
}

/// `value` as JSON text (`indent` < 0: one line). Invalid UTF-8 in strings
/// (from a request, a model or a file) becomes U+FFFD instead of throwing,
/// so that an answer can always be written.
inline std::string DumpJson(const nlohmann::json& value, int indent = -1) {
  return value.dump(indent, ' ', false,
                    nlohmann::json::error_handler_t::replace);
}

}  // namespace selp
