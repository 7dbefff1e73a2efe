#include "selp/automata/alphabet.h"

#include <algorithm>
#include <set>

namespace selp::automata {
namespace {

Result<void> CheckProps(const std::vector<std::string>& props) {
  if (props.size() > kMaxPropositions) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "automata.too_many_propositions",
                     "an alphabet holds at most 64 propositions, got " +
                         std::to_string(props.size()));
  }
  std::set<std::string> seen;
  for (const std::string& p : props) {
    if (p.empty() || !seen.insert(p).second) {
      return MakeError(
          ErrorCode::kInvalidArgument, "automata.duplicate_proposition",
          "proposition names must be unique and non-empty: '" + p + "'");
    }
  }
  return {};
}

}  // namespace

Result<Alphabet> Alphabet::Full(std::vector<std::string> props,
                                std::size_t max_letters) {
  std::sort(props.begin(), props.end());
  props.erase(std::unique(props.begin(), props.end()), props.end());
  if (auto ok = CheckProps(props); !ok) return Unexpected(ok.error());
  if (props.size() >= 63 || (std::size_t{1} << props.size()) > max_letters) {
    return MakeError(ErrorCode::kInvalidArgument, "automata.budget_exceeded",
                     "the full alphabet over " + std::to_string(props.size()) +
                         " propositions has more than " +
                         std::to_string(max_letters) + " letters");
  }
  Alphabet a;
  a.kind_ = AlphabetKind::kFull;
  a.letters_.resize(std::size_t{1} << props.size());
  for (std::size_t i = 0; i < a.letters_.size(); ++i) a.letters_[i] = i;
  a.props_ = std::move(props);
  return a;
}

Result<Alphabet> Alphabet::OneHot(std::vector<std::string> props) {
  if (auto ok = CheckProps(props); !ok) return Unexpected(ok.error());
  Alphabet a;
  a.kind_ = AlphabetKind::kOneHot;
  for (std::size_t i = 0; i < props.size(); ++i) {
    a.letters_.push_back(Letter{1} << i);
  }
  a.props_ = std::move(props);
  return a;
}

Result<Alphabet> Alphabet::Explicit(std::vector<std::string> props,
                                    std::vector<Letter> letters) {
  if (auto ok = CheckProps(props); !ok) return Unexpected(ok.error());
  const Letter all =
      props.size() == 64 ? ~Letter{0} : (Letter{1} << props.size()) - 1;
  std::set<Letter> seen;
  for (Letter l : letters) {
    if ((l & ~all) != 0 || !seen.insert(l).second) {
      return MakeError(ErrorCode::kInvalidArgument, "automata.bad_letter",
                       "letters must be distinct subsets of the propositions");
    }
  }
  Alphabet a;
  a.kind_ = AlphabetKind::kExplicit;
  a.props_ = std::move(props);
  a.letters_ = std::move(letters);
  return a;
}

int Alphabet::PropIndex(std::string_view name) const {
  for (std::size_t i = 0; i < props_.size(); ++i) {
    if (props_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<std::string> Alphabet::Names(Letter letter) const {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < props_.size(); ++i) {
    if ((letter >> i) & 1) names.push_back(props_[i]);
  }
  return names;
}

std::string_view Alphabet::kind_name() const {
  switch (kind_) {
    case AlphabetKind::kFull:
      return "full";
    case AlphabetKind::kOneHot:
      return "onehot";
    case AlphabetKind::kExplicit:
      return "explicit";
  }
  return "?";
}

}  // namespace selp::automata
