#include "selp/automata/export.h"

#include <algorithm>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "selp/common/check.h"
#include "selp/common/text.h"

namespace selp::automata {
namespace {

// A conjunction of literals: bit i of `care` says whether proposition i
// occurs, bit i of `value` with which polarity.
struct LetterCube {
  Letter care{0};
  Letter value{0};
};

std::vector<Letter> Project(std::vector<Letter> set, std::size_t bit) {
  for (Letter& l : set) l &= ~(Letter{1} << bit);
  std::sort(set.begin(), set.end());
  set.erase(std::unique(set.begin(), set.end()), set.end());
  return set;
}

bool Disjoint(const std::vector<Letter>& a, const std::vector<Letter>& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i] == b[j]) return false;
    a[i] < b[j] ? ++i : ++j;
  }
  return true;
}

// Cubes covering every letter of `on` and none of `off` (letters in
// neither are don't-cares), by Shannon expansion over propositions
// `bit`..n-1, skipping propositions that need not be tested.
void Cover(std::size_t bit, std::size_t n, std::vector<Letter> on,
           std::vector<Letter> off, LetterCube prefix,
           std::vector<LetterCube>& out) {
  if (on.empty()) return;
  if (off.empty() || bit == n) {
    out.push_back(prefix);
    return;
  }
  std::vector<Letter> on_p = Project(on, bit), off_p = Project(off, bit);
  if (Disjoint(on_p, off_p)) {
    Cover(bit + 1, n, std::move(on_p), std::move(off_p), prefix, out);
    return;
  }
  const Letter mask = Letter{1} << bit;
  for (int polarity = 1; polarity >= 0; --polarity) {
    std::vector<Letter> on_side, off_side;
    for (Letter l : on) {
      if (((l & mask) != 0) == (polarity == 1)) on_side.push_back(l);
    }
    for (Letter l : off) {
      if (((l & mask) != 0) == (polarity == 1)) off_side.push_back(l);
    }
    LetterCube cube = prefix;
    cube.care |= mask;
    if (polarity == 1) cube.value |= mask;
    Cover(bit + 1, n, std::move(on_side), std::move(off_side), cube, out);
  }
}

// `literal(i, positive)` prints one literal; cubes are joined with `and`,
// cubes with ` | `.
template <class Literal>
std::string PrintCover(const std::vector<LetterCube>& cubes, std::size_t n,
                       const std::string& and_op, const std::string& true_text,
                       const std::string& false_text, Literal literal) {
  if (cubes.empty()) return false_text;
  std::string text;
  for (std::size_t c = 0; c < cubes.size(); ++c) {
    std::vector<std::string> lits;
    for (std::size_t i = 0; i < n; ++i) {
      if ((cubes[c].care >> i) & 1) {
        lits.push_back(literal(i, ((cubes[c].value >> i) & 1) != 0));
      }
    }
    std::string cube;
    for (std::size_t i = 0; i < lits.size(); ++i) {
      cube += (i ? and_op : "") + lits[i];
    }
    if (lits.empty()) cube = true_text;
    if (cubes.size() > 1 && lits.size() > 1) cube = "(" + cube + ")";
    text += (c ? " | " : "") + cube;
  }
  return text;
}

// Enforces ExportLimits while an export grows.
class Guard {
 public:
  explicit Guard(const ExportLimits& limits)
      : limits_(limits), poller_(limits_.stop, 256) {}
  // `bytes`: the size of the export so far.
  [[nodiscard]] Result<void> Check(std::size_t bytes) {
    if (bytes > limits_.max_bytes) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "automata.response_budget_exceeded",
                       "the automaton's description exceeds the response "
                       "budget of " +
                           std::to_string(limits_.max_bytes) + " bytes");
    }
    if (poller_.Tick()) return Unexpected(limits_.stop.StopError("automata"));
    return {};
  }

 private:
  const ExportLimits& limits_;
  StopPoller poller_;
};

// The edges out of one state: destination -> the letter indices on it.
using OutEdges = std::map<State, std::vector<std::size_t>>;

// Exports walk the states one at a time, so their memory is the output
// (bounded by the response budget) plus one state's edges, not a copy of
// the whole transition table grouped by edge.
void EdgesFrom(const Dfa& dfa, State s, OutEdges& out) {
  out.clear();
  for (std::size_t l = 0; l < dfa.num_letters(); ++l) {
    out[dfa.Step(s, l)].push_back(l);
  }
}

std::string Unbounded(Result<std::string> text) {
  SELP_THROW_UNLESS(text.has_value(), "an unbounded export failed");
  return std::move(*text);
}

// Label of a group of letters. `exact`: letters outside the alphabet must
// not match (HOA readers see all of 2^AP); otherwise they are don't-cares,
// which gives short labels such as `a | b` for one-hot alphabets.
std::vector<LetterCube> Label(const Dfa& dfa,
                              const std::vector<std::size_t>& group,
                              bool exact) {
  const Alphabet& alphabet = dfa.alphabet();
  std::vector<Letter> on, off;
  std::vector<bool> in_group(alphabet.size(), false);
  for (std::size_t l : group) in_group[l] = true;
  for (std::size_t l = 0; l < alphabet.size(); ++l) {
    (in_group[l] ? on : off).push_back(alphabet.letters()[l]);
  }
  const std::size_t n = alphabet.props().size();
  if (exact && alphabet.kind() != AlphabetKind::kFull) {
    // HOA readers see all of 2^AP: write each letter as a full cube, so
    // that letters outside the alphabet match no edge.
    const Letter all = n >= 64 ? ~Letter{0} : (Letter{1} << n) - 1;
    std::vector<LetterCube> cubes;
    for (Letter l : on) cubes.push_back({all, l});
    return cubes;
  }
  std::sort(on.begin(), on.end());
  std::sort(off.begin(), off.end());
  std::vector<LetterCube> cubes;
  Cover(0, n, on, off, LetterCube{}, cubes);
  return cubes;
}

// `s` as a C-style string literal (HOA and DOT); a line break becomes
// "\n" (in DOT: a centred line break).
std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string NameLabel(const Dfa& dfa, const std::vector<LetterCube>& cubes) {
  const auto& props = dfa.alphabet().props();
  return PrintCover(cubes, props.size(), " & ", "1", "0",
                    [&](std::size_t i, bool positive) {
                      return (positive ? "" : "!") + props[i];
                    });
}

// Over the one-hot alphabet (letter l is proposition l alone), the letters
// of `group`, read under the one-hot constraint: `on` joined by `or_op`
// (`a | b`), or, when shorter, the letters left out, negated and joined by
// `and_op` (`!c & !d`); `all_text` for every letter. `name(i)` prints
// proposition i.
template <class Name>
std::string OneHotLabel(const Dfa& dfa, const std::vector<std::size_t>& group,
                        const std::string& or_op, const std::string& and_op,
                        const std::string& all_text, Name name) {
  const std::size_t k = dfa.num_letters();
  if (group.size() == k) return all_text;
  std::vector<bool> in_group(k, false);
  for (std::size_t l : group) in_group[l] = true;
  const bool positive = group.size() <= k - group.size();
  std::string text;
  for (std::size_t l = 0; l < k; ++l) {
    if (in_group[l] != positive) continue;
    if (!text.empty()) text += positive ? or_op : and_op;
    text += (positive ? "" : "!") + name(l);
  }
  return text;
}

bool IsOneHot(const Dfa& dfa) {
  return dfa.alphabet().kind() == AlphabetKind::kOneHot;
}

// The label JSON and DOT print: over the one-hot alphabet the letters
// (`a | b`, `!c`), otherwise a cover with the letters outside the alphabet
// as don't-cares.
std::string TextLabel(const Dfa& dfa, const std::vector<std::size_t>& group) {
  if (IsOneHot(dfa)) {
    const auto& props = dfa.alphabet().props();
    return OneHotLabel(dfa, group, " | ", " & ", "1",
                       [&](std::size_t l) { return props[l]; });
  }
  return NameLabel(dfa, Label(dfa, group, false));
}

// `Alias: @onehot` for HOA: exactly one of the n propositions is true, one
// full cube per proposition.
std::string OneHotAlias(std::size_t n) {
  std::string text = "Alias: @onehot";
  if (n == 0) return text + " f";
  for (std::size_t i = 0; i < n; ++i) {
    text += i ? " | " : " ";
    for (std::size_t j = 0; j < n; ++j) {
      text +=
          (j ? "&" : "") + std::string(i == j ? "" : "!") + std::to_string(j);
    }
  }
  return text;
}

// A one-hot HOA label: the constraint, then the letters as positive (or
// negated) atoms, exact over all of 2^AP.
std::string OneHotHoaLabel(const Dfa& dfa,
                           const std::vector<std::size_t>& group) {
  std::string letters =
      OneHotLabel(dfa, group, "|", "&", "",
                  [](std::size_t l) { return std::to_string(l); });
  if (letters.empty()) return "@onehot";
  const bool several_or = letters.find('|') != std::string::npos;
  return "@onehot&" + (several_or ? "(" + letters + ")" : letters);
}

}  // namespace

std::string ToHoa(const Dfa& dfa, const std::string& name) {
  return Unbounded(ToHoa(dfa, name, ExportLimits{}));
}

std::string ToDot(const Dfa& dfa, const std::string& name) {
  return Unbounded(ToDot(dfa, name, ExportLimits{}));
}

std::string ToJson(const Dfa& dfa) {
  return Unbounded(ToJson(dfa, ExportLimits{}));
}

Result<std::string> ToHoa(const Dfa& dfa, const std::string& name,
                          const ExportLimits& limits) {
  Guard guard(limits);
  std::ostringstream out;
  const auto& props = dfa.alphabet().props();
  out << "HOA: v1\n";
  if (!name.empty()) out << "name: " << Quote(name) << "\n";
  out << "States: " << dfa.num_states() << "\n";
  out << "Start: " << dfa.initial() << "\n";
  out << "AP: " << props.size();
  for (const std::string& p : props) out << " " << Quote(p);
  out << "\n";
  if (IsOneHot(dfa)) out << OneHotAlias(props.size()) << "\n";
  out << "acc-name: Buchi\nAcceptance: 1 Inf(0)\n";
  out << "properties: trans-labels explicit-labels state-acc deterministic";
  if (dfa.alphabet().kind() == AlphabetKind::kFull) out << " complete";
  out << "\n--BODY--\n";
  OutEdges edges;
  for (State s = 0; s < dfa.num_states(); ++s) {
    out << "State: " << s << (dfa.IsAccepting(s) ? " {0}" : "") << "\n";
    EdgesFrom(dfa, s, edges);
    for (const auto& [to, group] : edges) {
      if (auto ok = guard.Check(static_cast<std::size_t>(out.tellp())); !ok) {
        return Unexpected(ok.error());
      }
      if (IsOneHot(dfa)) {
        out << "[" << OneHotHoaLabel(dfa, group) << "] " << to << "\n";
        continue;
      }
      const auto cubes = Label(dfa, group, /*exact=*/true);
      out << "["
          << PrintCover(cubes, props.size(), "&", "t", "f",
                        [](std::size_t i, bool positive) {
                          return (positive ? "" : "!") + std::to_string(i);
                        })
          << "] " << to << "\n";
    }
  }
  out << "--END--\n";
  return out.str();
}

Result<std::string> ToDot(const Dfa& dfa, const std::string& name,
                          const ExportLimits& limits) {
  Guard guard(limits);
  std::ostringstream out;
  out << "digraph " << Quote(name.empty() ? "dfa" : name) << " {\n";
  out << "  rankdir=LR;\n  node [shape=circle];\n";
  out << "  init [shape=point, label=\"\"];\n";
  const auto sink = dfa.sink();
  for (State s = 0; s < dfa.num_states(); ++s) {
    out << "  " << s << " [label=\"" << s << "\""
        << (dfa.IsAccepting(s) ? ", shape=doublecircle" : "")
        << (sink == s ? ", style=dashed" : "") << "];\n";
  }
  out << "  init -> " << dfa.initial() << ";\n";
  OutEdges edges;
  for (State s = 0; s < dfa.num_states(); ++s) {
    EdgesFrom(dfa, s, edges);
    for (const auto& [to, group] : edges) {
      if (auto ok = guard.Check(static_cast<std::size_t>(out.tellp())); !ok) {
        return Unexpected(ok.error());
      }
      out << "  " << s << " -> " << to
          << " [label=" << Quote(TextLabel(dfa, group)) << "];\n";
    }
  }
  out << "}\n";
  return out.str();
}

Result<std::string> ToJson(const Dfa& dfa, const ExportLimits& limits) {
  Guard guard(limits);
  nlohmann::json j;
  j["states"] = dfa.num_states();
  j["initial"] = dfa.initial();
  j["props"] = dfa.alphabet().props();
  j["alphabet"] = std::string(dfa.alphabet().kind_name());
  nlohmann::json accepting = nlohmann::json::array();
  for (State s = 0; s < dfa.num_states(); ++s) {
    if (dfa.IsAccepting(s)) accepting.push_back(s);
  }
  j["accepting"] = std::move(accepting);
  const auto sink = dfa.sink();
  j["sink"] = sink ? nlohmann::json(*sink) : nlohmann::json(nullptr);
  nlohmann::json transitions = nlohmann::json::array();
  // Every (state, letter) pair is listed once, in at least 3 bytes: an
  // answer that cannot fit is refused before any of it is built.
  if (auto ok = guard.Check(3 * dfa.num_states() * dfa.num_letters()); !ok) {
    return Unexpected(ok.error());
  }
  // The serialised size so far, estimated from what each entry adds.
  std::size_t bytes = 64 + 8 * dfa.num_states();
  OutEdges edges;
  for (State s = 0; s < dfa.num_states(); ++s) {
    EdgesFrom(dfa, s, edges);
    for (const auto& [to, group] : edges) {
      nlohmann::json letters = nlohmann::json::array();
      for (std::size_t l : group) {
        std::vector<std::string> names =
            dfa.alphabet().Names(dfa.alphabet().letters()[l]);
        bytes += 3;
        for (const std::string& n : names) bytes += n.size() + 3;
        if (auto ok = guard.Check(bytes); !ok) return Unexpected(ok.error());
        letters.push_back(std::move(names));
      }
      std::string label = TextLabel(dfa, group);
      bytes += 64 + label.size();
      if (auto ok = guard.Check(bytes); !ok) return Unexpected(ok.error());
      transitions.push_back({{"from", s},
                             {"to", to},
                             {"label", std::move(label)},
                             {"letters", std::move(letters)}});
    }
  }
  j["transitions"] = std::move(transitions);
  return DumpJson(j);
}

namespace {

// Comma-joined `names`, broken into lines of about `width` characters.
std::string JoinWrapped(const std::vector<std::string>& names,
                        std::size_t width) {
  std::string out, line;
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::string item = names[i] + (i + 1 < names.size() ? "," : "");
    if (!line.empty() && line.size() + 1 + item.size() > width) {
      out += line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + item;
  }
  return out + line;
}

// One-hot letters are single actions: name them, or the few left out.
std::string ActionLabel(const Dfa& dfa, const std::vector<std::size_t>& group) {
  constexpr std::size_t kWidth = 28;
  const Alphabet& alphabet = dfa.alphabet();
  if (group.size() == alphabet.size()) return "any";
  std::vector<bool> in_group(alphabet.size(), false);
  for (std::size_t l : group) in_group[l] = true;
  std::vector<std::string> on, off;
  for (std::size_t l = 0; l < alphabet.size(); ++l) {
    const std::string name = alphabet.Names(alphabet.letters()[l]).front();
    (in_group[l] ? on : off).push_back(name);
  }
  if (on.size() > 2 && off.size() < on.size()) {
    return "not " + JoinWrapped(off, kWidth);
  }
  return JoinWrapped(on, kWidth);
}

}  // namespace

// Pictures are bounded by their own drawing budget (draw/), checked before.
std::size_t NumDrawnEdges(const Dfa& dfa) {
  std::size_t n = 0;
  OutEdges edges;
  for (State s = 0; s < dfa.num_states(); ++s) {
    EdgesFrom(dfa, s, edges);
    n += edges.size();
  }
  return n;
}

std::string ToPictureDot(const Dfa& dfa, const std::string& name) {
  std::ostringstream out;
  out << "digraph dfa {\n"
      << "  rankdir=LR; labelloc=t; fontname=\"Helvetica\"; fontsize=13;\n"
      << "  label=" << Quote(name) << ";\n"
      << "  node [shape=circle, fontname=\"Helvetica\", fontsize=12, "
         "style=filled, fillcolor=\"#f4f6fb\", color=\"#34405a\"];\n"
      << "  edge [fontname=\"Helvetica\", fontsize=10, color=\"#34405a\"];\n"
      << "  init [shape=point, label=\"\", width=0.08];\n";
  const auto sink = dfa.sink();
  for (State s = 0; s < dfa.num_states(); ++s) {
    out << "  " << s << " [label=\"" << s << "\"";
    if (dfa.IsAccepting(s))
      out << ", shape=doublecircle, fillcolor=\"#dff3e4\"";
    if (sink == s) {
      out << ", style=\"dashed,filled\", color=\"#9aa0a6\", "
             "fontcolor=\"#9aa0a6\", fillcolor=\"#fafafa\"";
    }
    out << "];\n";
  }
  out << "  init -> " << dfa.initial() << ";\n";
  const bool onehot = dfa.alphabet().kind() == AlphabetKind::kOneHot;
  OutEdges edges;
  for (State s = 0; s < dfa.num_states(); ++s) {
    EdgesFrom(dfa, s, edges);
    for (const auto& [to, group] : edges) {
      std::string label = onehot ? ActionLabel(dfa, group)
                                 : NameLabel(dfa, Label(dfa, group, false));
      if (label == "1") label = "true";
      out << "  " << s << " -> " << to << " [label=" << Quote(label);
      if (sink == to) {
        out << ", style=dashed, color=\"#9aa0a6\", fontcolor=\"#80868b\"";
      }
      out << "];\n";
    }
  }
  out << "}\n";
  return out.str();
}

namespace {

// 2^bits when it is exact in a double (JSON numbers), else nothing.
std::optional<std::uint64_t> PowerOfTwo(std::size_t bits) {
  if (bits > 53) return std::nullopt;
  return std::uint64_t{1} << bits;
}

int PopCount(std::uint64_t x) { return __builtin_popcountll(x); }

std::string CubeText(const automata::Cube& cube,
                     const std::vector<std::string>& props) {
  std::string text;
  for (std::size_t i = 0; i < props.size(); ++i) {
    const bool pos = (cube.pos >> i) & 1, neg = (cube.neg >> i) & 1;
    if (!pos && !neg) continue;
    text +=
        (text.empty() ? "" : " & ") + std::string(neg ? "!" : "") + props[i];
  }
  return text.empty() ? "1" : text;
}

std::string MarksText(const std::vector<std::uint32_t>& marks) {
  std::string text;
  for (std::uint32_t m : marks) {
    text += (text.empty() ? "{" : ",") + std::to_string(m);
  }
  return text.empty() ? text : text + "}";
}

std::string AcceptanceText(std::size_t sets) {
  if (sets == 0) return "t";
  std::string text;
  for (std::size_t i = 0; i < sets; ++i) {
    text += (i ? "&" : "") + ("Inf(" + std::to_string(i) + ")");
  }
  return text;
}

}  // namespace

AutomatonStats Stats(const Dfa& dfa) {
  AutomatonStats stats;
  stats.states = dfa.num_states();
  stats.props = dfa.alphabet().props().size();
  stats.letters = dfa.num_letters();
  stats.transitions =
      static_cast<std::uint64_t>(dfa.num_states()) * dfa.num_letters();
  stats.acceptance_sets = 1;
  std::vector<State> successors;
  for (State s = 0; s < dfa.num_states(); ++s) {
    if (dfa.IsAccepting(s)) ++stats.accepting;
    successors.clear();
    for (std::size_t l = 0; l < dfa.num_letters(); ++l) {
      successors.push_back(dfa.Step(s, l));
    }
    std::sort(successors.begin(), successors.end());
    stats.edges += static_cast<std::size_t>(
        std::unique(successors.begin(), successors.end()) - successors.begin());
  }
  return stats;
}

AutomatonStats Stats(const BuchiAutomaton& automaton) {
  AutomatonStats stats;
  stats.states = automaton.num_states();
  stats.props = automaton.props().size();
  stats.letters = PowerOfTwo(stats.props);
  stats.acceptance_sets = automaton.num_marks();
  std::uint64_t transitions = 0;
  bool exact = stats.letters.has_value();
  for (State s = 0; s < automaton.num_states(); ++s) {
    for (const BuchiAutomaton::Edge& e : automaton.edges(s)) {
      ++stats.edges;
      const auto free_props =
          stats.props - static_cast<std::size_t>(PopCount(e.label.pos) +
                                                 PopCount(e.label.neg));
      const auto letters = PowerOfTwo(free_props);
      if (!exact || !letters || transitions > (std::uint64_t{1} << 53)) {
        exact = false;
        continue;
      }
      transitions += *letters;
    }
  }
  if (exact && transitions <= (std::uint64_t{1} << 53)) {
    stats.transitions = transitions;
  }
  return stats;
}

Result<std::string> BuchiToHoa(const BuchiAutomaton& automaton,
                               const std::string& name,
                               const ExportLimits& limits) {
  Guard guard(limits);
  if (auto ok = guard.Check(0); !ok) return Unexpected(ok.error());
  // The tableau is bounded by the construction's budget; the text is
  // checked once written.
  std::string text = BuchiToHoa(automaton, name);
  if (auto ok = guard.Check(text.size()); !ok) return Unexpected(ok.error());
  return text;
}

Result<std::string> BuchiToDot(const BuchiAutomaton& automaton,
                               const std::string& name,
                               const ExportLimits& limits) {
  Guard guard(limits);
  std::ostringstream out;
  out << "digraph " << Quote(name.empty() ? "tgba" : name) << " {\n";
  out << "  rankdir=LR;\n  node [shape=circle];\n";
  out << "  init [shape=point, label=\"\"];\n";
  for (State s = 0; s < automaton.num_states(); ++s) {
    out << "  " << s << " [label=\"" << s
        << "\", tooltip=" << Quote(automaton.state_name(s)) << "];\n";
  }
  out << "  init -> " << automaton.initial() << ";\n";
  for (State s = 0; s < automaton.num_states(); ++s) {
    for (const BuchiAutomaton::Edge& e : automaton.edges(s)) {
      if (auto ok = guard.Check(static_cast<std::size_t>(out.tellp())); !ok) {
        return Unexpected(ok.error());
      }
      std::string label = CubeText(e.label, automaton.props());
      if (!e.marks.empty()) label += " " + MarksText(e.marks);
      out << "  " << s << " -> " << e.dst << " [label=" << Quote(label)
          << "];\n";
    }
  }
  out << "}\n";
  if (auto ok = guard.Check(static_cast<std::size_t>(out.tellp())); !ok) {
    return Unexpected(ok.error());
  }
  return out.str();
}

Result<std::string> BuchiToJson(const BuchiAutomaton& automaton,
                                const ExportLimits& limits) {
  Guard guard(limits);
  nlohmann::json j;
  j["states"] = automaton.num_states();
  j["initial"] = automaton.initial();
  j["props"] = automaton.props();
  j["alphabet"] = "full";
  j["acceptance"] = AcceptanceText(automaton.num_marks());
  j["acceptance_sets"] = automaton.num_marks();
  std::size_t bytes = 128;
  nlohmann::json obligations = nlohmann::json::array();
  for (State s = 0; s < automaton.num_states(); ++s) {
    bytes += automaton.state_name(s).size() + 4;
    obligations.push_back(automaton.state_name(s));
  }
  j["obligations"] = std::move(obligations);
  nlohmann::json transitions = nlohmann::json::array();
  for (State s = 0; s < automaton.num_states(); ++s) {
    for (const BuchiAutomaton::Edge& e : automaton.edges(s)) {
      std::string label = CubeText(e.label, automaton.props());
      bytes += 48 + label.size() + 4 * e.marks.size();
      if (auto ok = guard.Check(bytes); !ok) return Unexpected(ok.error());
      transitions.push_back({{"from", s},
                             {"to", e.dst},
                             {"label", std::move(label)},
                             {"marks", e.marks}});
    }
  }
  j["transitions"] = std::move(transitions);
  return DumpJson(j);
}

Result<BuchiAutomaton> WithProps(const BuchiAutomaton& automaton,
                                 const std::vector<std::string>& props) {
  if (props.size() > kMaxPropositions) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "automata.too_many_propositions",
                     "an alphabet holds at most 64 propositions, got " +
                         std::to_string(props.size()));
  }
  // Bit i of the automaton's cubes moves to bit where[i].
  std::vector<std::size_t> where;
  for (const std::string& p : automaton.props()) {
    auto it = std::find(props.begin(), props.end(), p);
    SELP_THROW_UNLESS(it != props.end(),
                      "WithProps: the new propositions include the old");
    where.push_back(static_cast<std::size_t>(it - props.begin()));
  }
  auto move_bits = [&](std::uint64_t bits) {
    std::uint64_t out = 0;
    for (std::size_t i = 0; i < where.size(); ++i) {
      if ((bits >> i) & 1) out |= std::uint64_t{1} << where[i];
    }
    return out;
  };
  std::vector<std::vector<BuchiAutomaton::Edge>> edges(automaton.num_states());
  std::vector<std::string> names;
  for (State s = 0; s < automaton.num_states(); ++s) {
    names.push_back(automaton.state_name(s));
    for (BuchiAutomaton::Edge e : automaton.edges(s)) {
      e.label = {move_bits(e.label.pos), move_bits(e.label.neg)};
      edges[s].push_back(std::move(e));
    }
  }
  return BuchiAutomaton(props, automaton.num_marks(), std::move(edges),
                        std::move(names));
}

}  // namespace selp::automata
