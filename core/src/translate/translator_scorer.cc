#include "selp/translate/translator_scorer.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <unordered_map>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "selp/automata/equivalence.h"
#include "selp/ltl/parser.h"
#include "selp/ltl/printer.h"

#include "readers.h"

namespace selp::translate {
namespace {

using internal::Reading;
using internal::Readings;
using Words = std::vector<std::string>;

Words LowerWords(std::string_view text) {
  Words out;
  std::string cur;
  for (char ch : text) {
    if (ch >= 'A' && ch <= 'Z') ch = static_cast<char>(ch - 'A' + 'a');
    if ((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_') {
      cur += ch;
    } else if (ch != '\'') {
      if (!cur.empty()) out.push_back(std::move(cur));
      cur.clear();
    }
  }
  if (!cur.empty()) out.push_back(std::move(cur));
  return out;
}

// Cue classes of the command's words (a word may give several).
std::vector<std::string> Cues(const Words& words) {
  static const std::vector<std::pair<std::string, std::set<std::string>>>
      kCues = {
          {"then",
           {"then", "afterwards", "afterward", "finally", "followed", "later",
            "lastly", "subsequently"}},
          {"after", {"after"}},
          {"before", {"before", "prior"}},
          {"until", {"until", "till", "til", "unless"}},
          {"neg",
           {"never", "not", "no", "dont", "avoid", "avoiding", "cannot", "cant",
            "without", "nor", "away", "forbidden"}},
          {"always", {"always", "globally", "forever", "constantly"}},
          {"cond", {"if", "whenever", "when", "every", "each", "anytime"}},
          {"once", {"once"}},
          {"next", {"next", "immediately", "right", "directly", "instantly"}},
          {"repeat",
           {"infinitely", "repeatedly", "patrol", "continuously", "again",
            "endlessly", "keep", "stop", "often"}},
          {"count",
           {"twice", "thrice", "times", "most", "least", "exactly", "more",
            "fewer", "less", "time"}},
          {"without", {"without"}},
          {"route",
           {"through", "via", "past", "from", "way", "passing", "take", "over",
            "along", "down", "across", "thru"}},
          {"stay", {"stay", "remain", "leave", "wait", "exit", "hold"}},
          {"together", {"together", "same", "simultaneously", "both"}},
          {"eventually", {"eventually", "sooner", "future", "some"}},
          {"order",
           {"order", "sequence", "respectively", "succession", "successively",
            "sequentially", "consecutively"}},
          {"any", {"any", "arbitrary", "whichever"}},
          {"or", {"or", "either"}},
          {"permission",
           {"may", "can", "allowed", "permitted", "free", "optionally"}},
          {"state", {"holds", "true", "happens", "occurs", "is", "are"}},
      };
  std::vector<std::string> out;
  for (const auto& [name, ws] : kCues) {
    if (std::any_of(words.begin(), words.end(),
                    [&](const std::string& w) { return ws.count(w) > 0; })) {
      out.push_back(name);
    }
  }
  return out;
}

bool IsCountWord(const std::string& w) {
  static const std::set<std::string> kCount = {"one",  "two", "three", "four",
                                               "five", "six", "seven", "eight"};
  return kCount.count(w) > 0 || (w.size() == 1 && w[0] >= '1' && w[0] <= '9');
}

// Cues of the command's structure that the word classes miss: a comma
// (clauses in order), a step count ("within the next two steps"), two
// conditions (nested or parallel rules) and an imperative after a
// "once" / "after" clause ("once you are on a, go to b": a sequence, where
// "once you go to a you must go to b" is a rule).
std::vector<std::string> StructureCues(std::string_view lifted_text,
                                       const Words& words) {
  std::vector<std::string> out;
  if (lifted_text.find(',') != std::string_view::npos) out.push_back("comma");
  static const std::set<std::string> kUnit = {"step",   "steps",    "state",
                                              "states", "instants", "ticks"};
  static const std::set<std::string> kCond = {"if", "whenever", "when"};
  int conditions = 0;
  bool steps = false;
  for (std::size_t i = 0; i < words.size(); ++i) {
    conditions += kCond.count(words[i]) > 0 ? 1 : 0;
    steps = steps || (i + 1 < words.size() && IsCountWord(words[i]) &&
                      kUnit.count(words[i + 1]) > 0);
  }
  if (steps) out.push_back("steps");
  // "a before b" orders when negated or obliged ("never b before a",
  // "you must visit a before b"); plain, it is a sequence.
  static const std::set<std::string> kOrdering = {
      "never",   "not",  "no",   "dont", "cannot", "cant", "avoid",
      "without", "must", "only", "have", "has",    "need", "required"};
  const auto has = [&](const std::set<std::string>& ws) {
    return std::any_of(words.begin(), words.end(),
                       [&](const std::string& w) { return ws.count(w) > 0; });
  };
  if (has({"before", "prior"}) && !has(kOrdering)) {
    out.push_back("plain_before");
  }
  if (conditions >= 2) out.push_back("two_conditions");
  // Phrases that order places: "one after the other", "stopping by a on
  // the way", "but visit a before that".
  const std::string text(lifted_text);
  auto phrase = [&](std::initializer_list<std::string_view> ps) {
    return std::any_of(ps.begin(), ps.end(), [&](std::string_view p) {
      return text.find(p) != std::string::npos;
    });
  };
  if (phrase({"one after the other", "one after another", "one by one",
              "in succession", "in that order", "in this order"})) {
    out.push_back("in_order");
  }
  if (phrase({"on the way", "on your way", "along the way", "en route"})) {
    out.push_back("on_the_way");
  }
  if (phrase({"before that", "before this", "before it"})) {
    out.push_back("before_that");
  }

  static const std::set<std::string> kModal = {
      "must",    "have", "has",    "need",  "needs", "should", "required",
      "allowed", "can",  "cannot", "never", "not",   "dont"};
  static const std::set<std::string> kImperative = {
      "go",    "visit",  "fly",     "head",   "move",  "navigate", "proceed",
      "reach", "travel", "walk",    "drive",  "enter", "return",   "continue",
      "find",  "make",   "descend", "ascend", "climb", "take",     "come"};
  const bool obligation =
      std::any_of(words.begin(), words.end(),
                  [&](const std::string& w) { return kModal.count(w) > 0; });
  const std::size_t comma = lifted_text.find(',');
  if (!obligation && comma != std::string_view::npos && !words.empty() &&
      (words.front() == "once" || words.front() == "after")) {
    const Words rest = LowerWords(lifted_text.substr(comma + 1));
    std::size_t k = 0;
    while (k < rest.size() && (rest[k] == "then" || rest[k] == "please" ||
                               rest[k] == "you" || rest[k] == "now")) {
      ++k;
    }
    if (k < rest.size() && kImperative.count(rest[k]) > 0) {
      out.push_back("leading_imperative");
    }
  }
  return out;
}

// The cue classes with "before" split: the corpora's "before" is negated
// or obliged and orders ("never b before a"); a plain "before" is a
// sequence and must not inherit those weights.
std::vector<std::string> CommandCues(std::string_view lifted_text,
                                     const Words& words) {
  std::vector<std::string> out = Cues(words);
  const std::vector<std::string> structure = StructureCues(lifted_text, words);
  const bool plain_before = std::find(structure.begin(), structure.end(),
                                      "plain_before") != structure.end();
  if (plain_before) std::erase(out, std::string("before"));
  out.insert(out.end(), structure.begin(), structure.end());
  return out;
}

bool Contains(ltl::Formula f, ltl::Op op) {
  bool found = false;
  ltl::ForEachNode(f, [&](ltl::Formula n) { found = found || n.op() == op; });
  return found;
}

// Operator-structure classes of a formula.
std::vector<std::string> Ops(ltl::Formula f) {
  std::set<std::string> out;
  ltl::ForEachNode(f, [&](ltl::Formula n) {
    switch (n.op()) {
      case ltl::Op::kFinally:
        if (Contains(n.child(0), ltl::Op::kFinally)) out.insert("F_nested");
        if (n.child(0).op() == ltl::Op::kAnd) out.insert("F_and");
        break;
      case ltl::Op::kGlobally: {
        const ltl::Op c = n.child(0).op();
        if (c == ltl::Op::kNot) out.insert("G_not");
        if (c == ltl::Op::kFinally) out.insert("G_F");
        if (c == ltl::Op::kImplies || c == ltl::Op::kOr) out.insert("G_imp");
        if (c == ltl::Op::kAtom || c == ltl::Op::kAnd) out.insert("G_state");
        if (c == ltl::Op::kNot && n.child(0).child(0).op() == ltl::Op::kAnd) {
          out.insert("G_not_and");
        }
        break;
      }
      case ltl::Op::kUntil:
        out.insert(n.child(0).op() == ltl::Op::kNot ? "U_neg" : "U");
        break;
      case ltl::Op::kNext:
      case ltl::Op::kWeakNext:
        out.insert("X");
        break;
      case ltl::Op::kStrongRelease:
      case ltl::Op::kRelease:
        out.insert("M");
        break;
      case ltl::Op::kWeakUntil:
        out.insert("W");
        break;
      case ltl::Op::kImplies:
        out.insert("imp");
        break;
      case ltl::Op::kEquiv:
        out.insert("iff");
        break;
      case ltl::Op::kOr:
        out.insert("or");
        break;
      default:
        break;
    }
  });
  if (f.op() == ltl::Op::kImplies) out.insert("imp_top");
  if (f.op() == ltl::Op::kNot) out.insert("not_top");
  return {out.begin(), out.end()};
}

// Atoms in order of first appearance in the printed formula.
Words AtomOrder(const std::string& printed,
                std::span<const std::string> placeholders) {
  Words out;
  for (const std::string& w : LowerWords(printed)) {
    if (std::find(placeholders.begin(), placeholders.end(), w) !=
            placeholders.end() &&
        std::find(out.begin(), out.end(), w) == out.end()) {
      out.push_back(w);
    }
  }
  return out;
}

// What a formula asks of each atom: reach it (under a top-level F or as an
// until's goal), or meet it only negated ("G (c -> X !b)" never asks for b).
struct Polarity {
  std::set<std::string> goals;
  std::set<std::string> forbidden;
};
// An until's guard ("!b U a") only delays b: its negated atoms count for
// neither sign, unless `with_guards`.
void AtomsBySign(ltl::Formula f, bool negated, std::set<std::string>* pos,
                 std::set<std::string>* neg, bool with_guards = false,
                 bool guard = false) {
  if (f.op() == ltl::Op::kAtom) {
    if (!negated) {
      pos->insert(f.name());
    } else if (!guard || with_guards) {
      neg->insert(f.name());
    }
    return;
  }
  const bool flip = f.op() == ltl::Op::kNot;
  const bool until = f.op() == ltl::Op::kUntil || f.op() == ltl::Op::kWeakUntil;
  for (std::size_t i = 0; i < f.num_children(); ++i) {
    AtomsBySign(f.child(i), negated != flip, pos, neg, with_guards,
                guard || (until && i == 0));
  }
}
void Goals(ltl::Formula f, std::set<std::string>* goals) {
  std::set<std::string> unused;
  switch (f.op()) {
    case ltl::Op::kAnd:
      for (std::size_t i = 0; i < f.num_children(); ++i) {
        Goals(f.child(i), goals);
      }
      break;
    case ltl::Op::kFinally:
      AtomsBySign(f.child(0), false, goals, &unused);
      break;
    case ltl::Op::kUntil:
      AtomsBySign(f.child(1), false, goals, &unused);
      break;
    default:
      break;
  }
}
Polarity PolarityOf(ltl::Formula f) {
  Polarity out;
  Goals(f, &out.goals);
  std::set<std::string> pos, neg;
  AtomsBySign(f, false, &pos, &neg);
  for (const std::string& a : neg) {
    if (pos.count(a) == 0) out.forbidden.insert(a);
  }
  return out;
}
bool Meet(const std::set<std::string>& a, const std::set<std::string>& b) {
  return std::any_of(a.begin(), a.end(),
                     [&](const std::string& e) { return b.count(e) > 0; });
}

// Whether an atom has one sign only in a candidate (pos / neg) and only
// the other in the reader's best reading.
bool Flipped(const std::set<std::string>& pos, const std::set<std::string>& neg,
             const std::set<std::string>& reader_pos,
             const std::set<std::string>& reader_neg) {
  auto one_way =
      [](const std::set<std::string>& a, const std::set<std::string>& not_a,
         const std::set<std::string>& b, const std::set<std::string>& not_b) {
        return std::any_of(a.begin(), a.end(), [&](const std::string& x) {
          return not_a.count(x) == 0 && b.count(x) > 0 && not_b.count(x) == 0;
        });
      };
  return one_way(pos, neg, reader_neg, reader_pos) ||
         one_way(neg, pos, reader_pos, reader_neg);
}

struct Source {
  bool present{false};
  double score{0};
  int rank{0};
  std::string pattern;
};

struct Pooled {
  std::string formula;
  ltl::Formula parsed;
  Source grammar;
  Source reader;
};

}  // namespace

double TranslatorWeights::Score(const Features& f) const {
  double s = 0;
  for (const auto& [name, value] : f) {
    if (auto it = weights.find(name); it != weights.end()) {
      s += it->second * value;
    }
  }
  return s;
}

TranslatorWeights TranslatorWeights::Untrained() {
  TranslatorWeights w;
  w.weights = {{"grammar_score", 1.0},
               {"reader_score", 1.0},
               {"src:reader", -3.0},
               {"src:both", 0.5}};
  w.description = "untrained: the readers' own scores, the grammar first";
  return w;
}

Result<TranslatorWeights> ParseTranslatorWeights(std::string_view text) {
  auto bad = [](const std::string& why) {
    return MakeError(ErrorCode::kInvalidArgument, "translator.bad_weights",
                     "translator weights: " + why);
  };
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return bad("not a JSON object");
  if (!j.contains("features") || !j["features"].is_array() ||
      !j.contains("weights") || !j["weights"].is_array() ||
      j["features"].size() != j["weights"].size()) {
    return bad("needs arrays 'features' and 'weights' of one length");
  }
  TranslatorWeights w;
  for (std::size_t i = 0; i < j["features"].size(); ++i) {
    if (!j["features"][i].is_string() || !j["weights"][i].is_number()) {
      return bad("feature " + std::to_string(i) + " is malformed");
    }
    w.weights[j["features"][i].get<std::string>()] =
        j["weights"][i].get<double>();
  }
  w.description = j.value("description", "");
  return w;
}

std::string TranslatorWeightsToJson(const TranslatorWeights& w) {
  nlohmann::ordered_json j;
  j["description"] = w.description;
  j["features"] = nlohmann::json::array();
  j["weights"] = nlohmann::json::array();
  for (const auto& [name, value] : w.weights) {
    j["features"].push_back(name);
    j["weights"].push_back(value);
  }
  return j.dump(1) + "\n";
}

Result<std::vector<PooledCandidate>> PoolCandidates(
    std::string_view lifted_text, std::span<const std::string> placeholders) {
  const Words words = LowerWords(lifted_text);
  Words named;
  for (const std::string& w : words) {
    if (std::find(placeholders.begin(), placeholders.end(), w) !=
            placeholders.end() &&
        std::find(named.begin(), named.end(), w) == named.end()) {
      named.push_back(w);
    }
  }
  if (named.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "translate.no_translation",
                     "the command names no known landmark or proposition",
                     {Violation{"/text", "no landmark found", std::nullopt}});
  }
  ltl::FormulaFactory factory;
  std::vector<Pooled> pool;
  auto add = [&](const Readings& readings, bool from_grammar) {
    int rank = 0;
    for (const Reading& r : readings) {
      auto parsed = ltl::ParseFormula(factory, r.formula);
      if (!parsed) continue;  // never: both readers print Spot syntax
      std::string text = ltl::ToString(*parsed);
      auto it = std::find_if(pool.begin(), pool.end(), [&](const Pooled& p) {
        return p.formula == text;
      });
      if (it == pool.end()) {
        pool.push_back({text, *parsed, {}, {}});
        it = pool.end() - 1;
      }
      Source& s = from_grammar ? it->grammar : it->reader;
      if (!s.present) s = {true, r.score, rank, r.pattern};
      ++rank;
    }
  };
  add(internal::ReadPatterns(lifted_text, placeholders), true);
  const internal::Composition comp =
      internal::ReadClauses(lifted_text, placeholders);
  add(comp.readings, false);
  if (pool.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "translate.no_translation",
                     "the command matches no known mission pattern",
                     {Violation{"/text", "no pattern matched", std::nullopt}});
  }
  std::vector<std::string> cues = CommandCues(lifted_text, words);
  // A place named twice ("go to a, then b, then back to a"): a revisit the
  // grammar's patterns cannot express.
  for (const std::string& p : named) {
    if (std::count(words.begin(), words.end(), p) >= 2) {
      cues.push_back("repeated_place");
      break;
    }
  }
  // "go to b, but first a": a step marked first after another place, so
  // the text order is not the visiting order.
  bool late_first = false;
  bool seen_place = false;
  for (const std::string& w : words) {
    seen_place =
        seen_place || std::find(named.begin(), named.end(), w) != named.end();
    late_first =
        late_first ||
        (seen_place && (w == "first" || w == "firstly" || w == "beforehand"));
  }
  // The reader's best reading: a candidate that forbids a place it must
  // reach ("go to a but stay away from b" read as G !a & G !b), or asks
  // for a place it forbids, contradicts the clauses' own polarity.
  Polarity reader_best;
  // The signs the reader's best reading gives each atom, guards included
  // ("stay off a until b": a only negated, where "stay in a until b"
  // holds it).
  std::set<std::string> reader_pos, reader_neg;
  for (const Pooled& p : pool) {
    if (p.reader.present && p.reader.rank == 0) {
      reader_best = PolarityOf(p.parsed);
      AtomsBySign(p.parsed, false, &reader_pos, &reader_neg, true);
    }
  }
  std::vector<PooledCandidate> out;
  for (const Pooled& p : pool) {
    Features f;
    const Polarity polarity = PolarityOf(p.parsed);
    if (Meet(polarity.forbidden, reader_best.goals)) {
      f.emplace_back("forbids_reader_goal", 1);
    }
    if (Meet(polarity.goals, reader_best.forbidden)) {
      f.emplace_back("reaches_reader_forbidden", 1);
    }
    std::set<std::string> pos, neg;
    AtomsBySign(p.parsed, false, &pos, &neg, true);
    if (Flipped(pos, neg, reader_pos, reader_neg)) {
      f.emplace_back("flips_reader_sign", 1);
    }
    const std::string src = p.grammar.present && p.reader.present ? "both"
                            : p.grammar.present                   ? "grammar"
                                                                  : "reader";
    f.emplace_back("src:" + src, 1);
    if (p.grammar.present) {
      f.emplace_back("grammar_score", p.grammar.score);
      if (p.grammar.rank == 0) f.emplace_back("grammar_top", 1);
      // "ordered_visit+global_avoidance": each part is a pattern.
      std::string pat = p.grammar.pattern;
      for (std::size_t from = 0; from <= pat.size();) {
        std::size_t to = pat.find('+', from);
        if (to == std::string::npos) to = pat.size();
        const std::string name = "pattern:" + pat.substr(from, to - from);
        f.emplace_back(name, 1);
        if (comp.spec) f.emplace_back("spec*" + name, 1);
        // A Lang2LTL pattern over a long command of ordered clauses is
        // often a misreading ("..., and after that return to d").
        if (comp.clauses >= 3) f.emplace_back(name + "*long", 1);
        from = to + 1;
      }
    }
    if (p.reader.present) {
      f.emplace_back("reader_score", p.reader.score);
      if (p.reader.rank == 0) f.emplace_back("reader_top", 1);
      f.emplace_back("reader_dangling", comp.dangling);
      f.emplace_back("reader_clauses", std::min(comp.clauses, 6));
      if (comp.clauses >= 3) f.emplace_back("reader_long", 1);
      // The reader's constructions ("bounded_next", "weak_until",
      // "precedence", …): how far to trust each is learned.
      std::set<std::string> parts;
      const std::string& pat = p.reader.pattern;
      for (std::size_t from = pat.find(':') + 1; from < pat.size();) {
        std::size_t to = pat.find(';', from);
        if (to == std::string::npos) to = pat.size();
        if (to > from) parts.insert(pat.substr(from, to - from));
        from = to + 1;
      }
      for (const std::string& part : parts) {
        f.emplace_back("rpat:" + part, 1);
      }
    }
    const std::vector<std::string> ops = Ops(p.parsed);
    for (const std::string& o : ops) f.emplace_back("op:" + o, 1);
    const bool grammar_top = p.grammar.present && p.grammar.rank == 0;
    const bool reader_top = p.reader.present && p.reader.rank == 0;
    // Property English ("a holds infinitely often or b holds next") is
    // outside the mission patterns of the grammar.
    if (comp.denied_frame) f.emplace_back("denied_frame*src:" + src, 1);
    if (comp.spec) {
      f.emplace_back("spec*src:" + src, 1);
      if (grammar_top) f.emplace_back("spec*grammar_top", 1);
      if (reader_top) f.emplace_back("spec*reader_top", 1);
    }
    if (reader_top && comp.clauses >= 2) {
      f.emplace_back("reader_top*multi_clause", 1);
    }
    if (comp.clauses >= 3 && comp.dangling == 0) {
      if (reader_top) f.emplace_back("reader_top*long", 1);
      if (grammar_top) f.emplace_back("grammar_top*long", 1);
    }
    for (const std::string& c : cues) {
      f.emplace_back("cue:" + c + "*src:" + src, 1);
      // Which reader to trust depends on the cues.
      if (grammar_top) f.emplace_back("cue:" + c + "*grammar_top", 1);
      if (reader_top) f.emplace_back("cue:" + c + "*reader_top", 1);
      for (const std::string& o : ops) {
        f.emplace_back("cue:" + c + "*op:" + o, 1);
      }
    }
    const std::size_t conjuncts =
        p.parsed.op() == ltl::Op::kAnd ? p.parsed.num_children() : 1;
    const int diff = static_cast<int>(conjuncts) - std::max(comp.clauses, 1);
    f.emplace_back("conjuncts_minus_clauses", std::clamp(diff, -3, 3));
    if (diff == 0) f.emplace_back("conjuncts_eq_clauses", 1);
    const Words order = AtomOrder(p.formula, named);
    f.emplace_back("atoms_missing",
                   static_cast<double>(named.size() - order.size()));
    if (order.size() >= 2) {
      const std::string name =
          order == Words(named.begin(),
                         named.begin() +
                             static_cast<std::ptrdiff_t>(order.size()))
              ? "order_text"
              : "order_other";
      f.emplace_back(name, 1);
      if (late_first) f.emplace_back("late_first*" + name, 1);
    }
    f.emplace_back("size",
                   std::min(p.formula.size(), std::size_t{400}) / 100.0);
    out.push_back({p.formula,
                   p.grammar.present ? p.grammar.pattern : p.reader.pattern,
                   std::move(f)});
  }
  return out;
}

Result<TranslatorTrainingReport> TrainTranslatorScorer(
    std::span<const TranslatorExample> examples,
    const TranslatorTrainingOptions& options) {
  // Feature index over the training pools.
  std::unordered_map<std::string, int> index;
  std::vector<std::string> names;
  struct Row {
    std::vector<std::vector<std::pair<int, double>>> x;  // per candidate
    std::vector<bool> correct;
    double weight{1};
  };
  std::vector<Row> rows;
  TranslatorTrainingReport report;
  const TranslatorWeights untrained = TranslatorWeights::Untrained();
  for (const TranslatorExample& ex : examples) {
    ++report.examples;
    auto pool = PoolCandidates(ex.lifted_text, ex.placeholders);
    if (!pool) continue;
    ltl::FormulaFactory factory;
    auto truth = ltl::ParseFormula(factory, ex.truth);
    if (!truth) {
      return MakeError(ErrorCode::kInvalidArgument, "translator.bad_example",
                       "ground truth '" + ex.truth + "' does not parse");
    }
    Row row;
    row.weight = ex.weight;
    bool any = false;
    std::size_t best = 0;
    double best_score = -1e300;
    for (std::size_t i = 0; i < pool->size(); ++i) {
      const PooledCandidate& c = (*pool)[i];
      auto f = ltl::ParseFormula(factory, c.formula);
      bool ok = false;
      if (f) {
        auto eq = automata::CheckLtlfEquivalence(*f, *truth);
        ok = eq && eq->equivalent;
      }
      row.correct.push_back(ok);
      any = any || ok;
      const double s = untrained.Score(c.features);
      if (s > best_score) {
        best_score = s;
        best = i;
      }
      std::vector<std::pair<int, double>> x;
      for (const auto& [name, value] : c.features) {
        auto [it, inserted] =
            index.emplace(name, static_cast<int>(names.size()));
        if (inserted) names.push_back(name);
        x.emplace_back(it->second, value);
      }
      row.x.push_back(std::move(x));
    }
    if (!any) continue;
    ++report.reachable;
    report.top1_untrained += row.correct[best] ? 1 : 0;
    rows.push_back(std::move(row));
  }
  // Start from the untrained weights; gradient ascent on
  // log sum_{correct} p - log sum_{all} p, one example at a time.
  Eigen::VectorXd w =
      Eigen::VectorXd::Zero(static_cast<Eigen::Index>(names.size()));
  for (const auto& [name, value] : untrained.weights) {
    if (auto it = index.find(name); it != index.end()) w[it->second] = value;
  }
  std::vector<std::size_t> order(rows.size());
  std::iota(order.begin(), order.end(), 0);
  std::uint64_t state = options.seed;
  auto next = [&state] {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  Eigen::VectorXd grad_sq = Eigen::VectorXd::Constant(w.size(), 1e-8);
  for (int epoch = 0; epoch < options.epochs; ++epoch) {
    for (std::size_t k = order.size(); k > 1; --k) {
      std::swap(order[k - 1], order[next() % k]);
    }
    for (std::size_t r : order) {
      const Row& row = rows[r];
      const std::size_t n = row.x.size();
      Eigen::VectorXd s(static_cast<Eigen::Index>(n));
      for (std::size_t i = 0; i < n; ++i) {
        double v = 0;
        for (const auto& [j, x] : row.x[i]) v += w[j] * x;
        s[static_cast<Eigen::Index>(i)] = v;
      }
      const double m = s.maxCoeff();
      Eigen::VectorXd p = (s.array() - m).exp();
      Eigen::VectorXd q = p;
      for (std::size_t i = 0; i < n; ++i) {
        if (!row.correct[i]) q[static_cast<Eigen::Index>(i)] = 0;
      }
      p /= p.sum();
      q /= q.sum();
      // d/dw = E_q[x] - E_p[x]; AdaGrad steps keep rare features stable.
      std::unordered_map<int, double> g;
      for (std::size_t i = 0; i < n; ++i) {
        const double c =
            q[static_cast<Eigen::Index>(i)] - p[static_cast<Eigen::Index>(i)];
        if (c == 0) continue;
        for (const auto& [j, x] : row.x[i]) g[j] += row.weight * c * x;
      }
      std::vector<std::pair<int, double>> sorted(g.begin(), g.end());
      std::sort(sorted.begin(), sorted.end());
      for (const auto& [j, gj] : sorted) {
        const double step = gj - options.l2 * w[j];
        grad_sq[j] += step * step;
        w[j] += options.learning_rate * step / std::sqrt(grad_sq[j]);
      }
    }
  }
  // Features no example showed keep their untrained weights (with no
  // usable example at all, the result is the untrained model).
  report.weights = untrained;
  for (std::size_t j = 0; j < names.size(); ++j) {
    const double v = w[static_cast<Eigen::Index>(j)];
    if (v != 0) {
      report.weights.weights[names[j]] = v;
    } else {
      report.weights.weights.erase(names[j]);
    }
  }
  for (const Row& row : rows) {
    std::size_t best = 0;
    double best_score = -1e300;
    for (std::size_t i = 0; i < row.x.size(); ++i) {
      double v = 0;
      for (const auto& [j, x] : row.x[i]) v += w[j] * x;
      if (v > best_score) {
        best_score = v;
        best = i;
      }
    }
    report.top1_trained += row.correct[best] ? 1 : 0;
  }
  return report;
}

}  // namespace selp::translate
