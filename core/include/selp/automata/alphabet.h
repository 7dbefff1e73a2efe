/// @file
/// Alphabets for finite-trace automata. A letter is the set of propositions
/// true at one step, stored as a bit mask over an ordered proposition list
/// (bit i = props[i]). Three kinds: the full alphabet 2^AP (equivalence), the
/// one-hot alphabet (exactly one proposition per step: planning), and an
/// explicit list of letters.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "selp/common/error.h"

namespace selp::automata {

using Letter = std::uint64_t;

/// At most this many propositions fit in a Letter.
inline constexpr std::size_t kMaxPropositions = 64;

enum class AlphabetKind { kFull, kOneHot, kExplicit };

class Alphabet {
 public:
  /// All 2^n valuations of `props` (sorted, unique). Fails with
  /// automata.budget_exceeded if 2^n > max_letters.
  [[nodiscard]] static Result<Alphabet> Full(std::vector<std::string> props,
                                             std::size_t max_letters = 1u
                                                                       << 16);
  /// One letter per proposition, in the given order (unique names).
  [[nodiscard]] static Result<Alphabet> OneHot(std::vector<std::string> props);
  /// The given letters over `props`, in the given order (no duplicates).
  [[nodiscard]] static Result<Alphabet> Explicit(std::vector<std::string> props,
                                                 std::vector<Letter> letters);

  [[nodiscard]] AlphabetKind kind() const { return kind_; }
  [[nodiscard]] const std::vector<std::string>& props() const { return props_; }
  [[nodiscard]] const std::vector<Letter>& letters() const { return letters_; }
  [[nodiscard]] std::size_t size() const { return letters_.size(); }
  /// Index of proposition `name` in props(), or -1.
  [[nodiscard]] int PropIndex(std::string_view name) const;
  /// The names of the propositions true in `letter`, in props() order.
  [[nodiscard]] std::vector<std::string> Names(Letter letter) const;
  /// "full", "onehot" or "explicit".
  [[nodiscard]] std::string_view kind_name() const;

  friend bool operator==(const Alphabet&, const Alphabet&) = default;

 private:
  AlphabetKind kind_{AlphabetKind::kFull};
  std::vector<std::string> props_;
  std::vector<Letter> letters_;
};

}  // namespace selp::automata
