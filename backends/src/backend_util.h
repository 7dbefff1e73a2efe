/// @file
/// Helpers shared by the HTTP backends: running independent requests on a
/// few threads, seeds on the wire, JSON shape checks.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "selp/common/error.h"

#include "http_transport.h"

namespace selp::backends::internal {

/// Runs `fn(i)` (returning Result<T>) for i in [0, count) on up to `workers`
/// threads. After the first error the remaining items are skipped; the
/// error of the lowest failing index is returned. Exceptions become
/// bad_response errors of `backend`.
template <class T, class F>
Result<std::vector<T>> ParallelMap(std::size_t count, int workers,
                                   const std::string& backend, F&& fn) {
  std::vector<std::optional<Result<T>>> out(count);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  const auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < count;) {
      if (failed.load()) continue;
      try {
        out[i].emplace(fn(i));
      } catch (const std::exception& e) {
        out[i].emplace(BadResponse(backend, e.what()));
      }
      if (!out[i]->has_value()) failed.store(true);
    }
  };
  const std::size_t threads = std::min<std::size_t>(
      count, static_cast<std::size_t>(std::max(1, workers)));
  {
    std::vector<std::jthread> pool;
    for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
  }
  std::vector<T> values;
  values.reserve(count);
  for (auto& item : out) {
    if (item && !item->has_value()) return Unexpected(item->error());
  }
  for (auto& item : out) {
    if (!item) return BadResponse(backend, "a request was skipped");
    values.push_back(std::move(**item));
  }
  return values;
}

/// The seed sent to servers: below 2^31 - 1, which every server accepts as
/// a fixed seed (llama.cpp's uint32 with 0xFFFFFFFF = random, int32 seeds).
inline std::int64_t WireSeed(std::uint64_t seed) {
  return static_cast<std::int64_t>(seed % 0x7fffffffULL);
}

/// Sets `body["stop"]` to the backend's configured stop strings followed by
/// the call's own (nothing when both are empty).
inline void AddStopStrings(nlohmann::json& body,
                           const std::vector<std::string>& configured,
                           const std::vector<std::string>& per_call) {
  if (configured.empty() && per_call.empty()) return;
  std::vector<std::string> stops = configured;
  stops.insert(stops.end(), per_call.begin(), per_call.end());
  body["stop"] = std::move(stops);
}

/// `object[key]` if it is a string.
inline const std::string* StringField(const nlohmann::json& object,
                                      const char* key) {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it != object.end() && it->is_string()
             ? it->get_ptr<const std::string*>()
             : nullptr;
}

/// `object[key]` if it is an array.
inline const nlohmann::json* ArrayField(const nlohmann::json& object,
                                        const char* key) {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it != object.end() && it->is_array() ? &*it : nullptr;
}

/// The index of `text` in `choices`, if any.
inline std::optional<std::size_t> FindChoice(
    const std::vector<std::string>& choices, const std::string& text) {
  const auto it = std::find(choices.begin(), choices.end(), text);
  if (it == choices.end()) return std::nullopt;
  return static_cast<std::size_t>(it - choices.begin());
}

// A GBNF string literal (code points; `"`, `\` and control characters
// escaped).
inline std::string GbnfLiteral(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (u < 0x20 || u == 0x7f) {
          char buffer[8];
          std::snprintf(buffer, sizeof buffer, "\\x%02X", u);
          out += buffer;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

// `root ::= "a" | "b" …`: exactly one of `choices`.
inline std::string GbnfChoices(const std::vector<std::string>& choices) {
  std::string grammar = "root ::= ";
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (i > 0) grammar += " | ";
    grammar += GbnfLiteral(choices[i]);
  }
  return grammar;
}

/// At most 80 printable characters of `text`, quoted, for messages.
inline std::string Quote(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (out.size() > 80) {
      out += "...";
      break;
    }
    const auto u = static_cast<unsigned char>(c);
    out += (u >= 0x20 && u < 0x7f) ? c : '?';
  }
  return out + "\"";
}

}  // namespace selp::backends::internal
