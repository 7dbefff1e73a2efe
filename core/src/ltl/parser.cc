#include "selp/ltl/parser.h"

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "selp/common/check.h"
#include "selp/ltl/printer.h"

namespace selp::ltl {
namespace {

// Largest n accepted in X[n], F[n:m], G[n:m] (Spot's own limit is far higher,
// but the expansion is linear in the bound).
constexpr std::uint32_t kMaxBound = 100000;

enum class Tok : std::uint8_t {
  kEnd,
  kTrue,
  kFalse,
  kAtom,
  // Prefix operators.
  kNot,
  kNext,
  kWeakNext,
  kFinally,
  kGlobally,
  kBounded,  // X[n], F[n:m], G[n:m] and their strong versions
  // Binary operators.
  kImplies,
  kEquiv,
  kOr,
  kXor,
  kAnd,
  kStar,  // `*`: an and that binds tighter than `&`
  kUntil,
  kWeakUntil,
  kRelease,
  kStrongRelease,
  // Others.
  kLParen,
  kRParen,
  kPostNot,  // `=0`
  kPostId,   // `=1`
  kUnsupported,
};

// The sugar of a kBounded token. `letter` is kNext, kFinally or kGlobally.
struct Bound {
  Op letter{Op::kNext};
  std::uint32_t lo{0};
  std::uint32_t hi{0};
  bool unbounded{false};
  bool strong{false};
};

struct Token {
  Tok kind{Tok::kEnd};
  std::size_t begin{0};
  std::size_t end{0};
  std::string name;  // atoms
  Bound bound;       // kBounded
};

bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsAlpha(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}
bool IsWordChar(char c) {
  return IsAlpha(c) || IsDigit(c) || c == '_' || c == '.';
}
bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
bool IsOneOf(char c, std::string_view set) {
  return set.find(c) != std::string_view::npos;
}
bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

// Bare atoms: [a-zA-EH-WYZ_.][a-zA-Z0-9_.]* or [FGX][0-9][a-zA-Z0-9_.]*.
bool MatchesAtomRule(std::string_view w) {
  if (w.empty()) return false;
  for (char c : w) {
    if (!IsWordChar(c)) return false;
  }
  if (IsDigit(w[0])) return false;
  if (IsOneOf(w[0], "FGX")) return w.size() > 1 && IsDigit(w[1]);
  return true;
}

tl::unexpected<Error> Fail(std::string_view reason, const std::string& detail,
                           std::size_t begin, std::size_t end) {
  return MakeError(ErrorCode::kInvalidArgument,
                   "ltl.parse." + std::string(reason),
                   detail + " at offset " + std::to_string(begin),
                   {Violation{"", detail, Span{begin, end}}});
}

// Punctuation and non-ASCII spellings, longest first where they share a
// prefix. Words (letters, digits) are lexed separately.
struct Spelling {
  std::string_view text;
  Tok kind;
};
constexpr Spelling kSpellings[] = {
    // PSL / SERE operators, which we do not support.
    {"|->", Tok::kUnsupported},
    {"|=>", Tok::kUnsupported},
    {"[]->", Tok::kUnsupported},
    {"[]=>", Tok::kUnsupported},
    {"<>->", Tok::kUnsupported},
    {"<>=>", Tok::kUnsupported},
    {"[*", Tok::kUnsupported},
    {"[+", Tok::kUnsupported},
    {"[=", Tok::kUnsupported},
    {"[-", Tok::kUnsupported},
    {"[:", Tok::kUnsupported},
    {"##", Tok::kUnsupported},
    {"{", Tok::kUnsupported},
    {"}", Tok::kUnsupported},
    {";", Tok::kUnsupported},
    {":", Tok::kUnsupported},
    {"↦", Tok::kUnsupported},
    {"⤇", Tok::kUnsupported},
    // LTL.
    {"<-->", Tok::kEquiv},
    {"<->", Tok::kEquiv},
    {"<=>", Tok::kEquiv},
    {"↔", Tok::kEquiv},
    {"⇔", Tok::kEquiv},
    {"-->", Tok::kImplies},
    {"->", Tok::kImplies},
    {"=>", Tok::kImplies},
    {"→", Tok::kImplies},
    {"⟶", Tok::kImplies},
    {"⇒", Tok::kImplies},
    {"⟹", Tok::kImplies},
    {"=0", Tok::kPostNot},
    {"=1", Tok::kPostId},
    {"&&", Tok::kAnd},
    {"&", Tok::kAnd},
    {"/\\", Tok::kAnd},
    {"∧", Tok::kAnd},
    {"∩", Tok::kAnd},
    {"*", Tok::kStar},
    {"||", Tok::kOr},
    {"|", Tok::kOr},
    {"\\/", Tok::kOr},
    {"+", Tok::kOr},
    {"∨", Tok::kOr},
    {"∪", Tok::kOr},
    {"^", Tok::kXor},
    {"⊕", Tok::kXor},
    {"!", Tok::kNot},
    {"~", Tok::kNot},
    {"¬", Tok::kNot},
    {"()", Tok::kNext},
    {"○", Tok::kNext},
    {"◯", Tok::kNext},
    {"Ⓧ", Tok::kNext},
    {"<>", Tok::kFinally},
    {"◇", Tok::kFinally},
    {"⋄", Tok::kFinally},
    {"♢", Tok::kFinally},
    {"[]", Tok::kGlobally},
    {"□", Tok::kGlobally},
    {"⬜", Tok::kGlobally},
    {"◻", Tok::kGlobally},
    {"(", Tok::kLParen},
    {")", Tok::kRParen},
};

// Length of the UTF-8 sequence starting with `c` (1 for stray bytes).
std::size_t Utf8Length(unsigned char c) {
  if (c >= 0xF0 && c < 0xF8) return 4;
  if (c >= 0xE0) return c < 0xF0 ? 3 : 1;
  if (c >= 0xC0) return 2;
  return 1;
}

// Skips blanks and (nested) comments starting at `pos`.
Result<std::size_t> SkipBlanks(std::string_view text, std::size_t pos) {
  while (pos < text.size()) {
    if (IsBlank(text[pos])) {
      ++pos;
    } else if (text.substr(pos, 2) == "/*") {
      std::size_t depth = 1, q = pos + 2;
      while (q < text.size() && depth > 0) {
        if (text.substr(q, 2) == "/*") {
          ++depth;
          q += 2;
        } else if (text.substr(q, 2) == "*/") {
          --depth;
          q += 2;
        } else {
          ++q;
        }
      }
      if (depth > 0) {
        return Fail("unclosed_comment", "unclosed comment", pos, text.size());
      }
      pos = q;
    } else {
      break;
    }
  }
  return pos;
}

// Reads `"..."` at `pos`; a backslash takes the next byte literally (so `\"`
// and `\\` are the escapes), as in Spot. Sets `*end` past the closing quote.
Result<std::string> ReadQuoted(std::string_view text, std::size_t pos,
                               std::size_t* end) {
  std::string name;
  std::size_t q = pos + 1;
  while (q < text.size() && text[q] != '"') {
    if (text[q] == '\\' && q + 1 < text.size()) ++q;
    name += text[q++];
  }
  if (q >= text.size()) {
    return Fail("unclosed_string", "unclosed string", pos, text.size());
  }
  *end = q + 1;
  if (name.empty()) {
    return Fail("unexpected_token", "empty atomic proposition \"\"", pos, *end);
  }
  return name;
}

// Tokens of Spot's infix syntax. Like Spot's lexer it remembers whether the
// previous token ended an operand: a word starting with M, R, U, V or W is
// then a binary operator followed by the rest of the word (`p=0Uq=1`).
class Lexer {
 public:
  explicit Lexer(std::string_view text) : text_(text) {}

  Result<Token> Next() {
    auto skipped = SkipBlanks(text_, pos_);
    if (!skipped) return tl::unexpected(skipped.error());
    pos_ = *skipped;
    Token tok;
    tok.begin = pos_;
    if (pos_ >= text_.size()) {
      tok.end = pos_;
      return tok;
    }
    if (auto scanned = Scan(tok); !scanned) {
      return tl::unexpected(scanned.error());
    }
    pos_ = tok.end;
    after_operand_ = tok.kind == Tok::kAtom || tok.kind == Tok::kTrue ||
                     tok.kind == Tok::kFalse || tok.kind == Tok::kRParen ||
                     tok.kind == Tok::kPostNot || tok.kind == Tok::kPostId;
    return tok;
  }

 private:
  Result<void> Scan(Token& tok) {
    const char c = text_[pos_];
    if (c == '"') {
      auto name = ReadQuoted(text_, pos_, &tok.end);
      if (!name) return tl::unexpected(name.error());
      tok.kind = Tok::kAtom;
      tok.name = std::move(*name);
      return {};
    }
    if (IsWordChar(c)) return ScanWord(tok);
    for (const Spelling& s : kSpellings) {
      if (s.text[0] == c && text_.substr(pos_, s.text.size()) == s.text) {
        tok.kind = s.kind;
        tok.end = pos_ + s.text.size();
        if (s.kind == Tok::kUnsupported) {
          return Fail(
              "unsupported",
              "unsupported PSL/SERE operator '" + std::string(s.text) + "'",
              tok.begin, tok.end);
        }
        return {};
      }
    }
    const std::size_t len = std::min(Utf8Length(static_cast<unsigned char>(c)),
                                     text_.size() - pos_);
    return Fail(
        "invalid_character",
        "invalid character '" + std::string(text_.substr(pos_, len)) + "'",
        pos_, pos_ + len);
  }

  Result<void> ScanWord(Token& tok) {
    std::size_t end = pos_;
    while (end < text_.size() && IsWordChar(text_[end])) ++end;
    const std::string_view w = text_.substr(pos_, end - pos_);
    const char c0 = w[0];
    auto one_char = [&](Tok kind) {
      tok.kind = kind;
      tok.end = pos_ + 1;
      return Result<void>{};
    };
    auto whole = [&](Tok kind) {
      tok.kind = kind;
      tok.end = end;
      if (kind == Tok::kAtom) tok.name = std::string(w);
      return Result<void>{};
    };
    if (IsDigit(c0)) {
      if (c0 == '0') return one_char(Tok::kFalse);
      if (c0 == '1') return one_char(Tok::kTrue);
      return Fail("invalid_character",
                  "invalid character '" + std::string(1, c0) + "'", pos_,
                  pos_ + 1);
    }
    if (after_operand_ && IsOneOf(c0, "MRUVW")) return one_char(BinaryOf(c0));
    if (EqualsIgnoreCase(w, "true")) return whole(Tok::kTrue);
    if (EqualsIgnoreCase(w, "false")) return whole(Tok::kFalse);
    if (w == "xor") return whole(Tok::kXor);
    if (w.size() == 1 && IsOneOf(c0, "MRUVW")) return whole(BinaryOf(c0));
    if (w == "N" || w == "WX") return whole(Tok::kWeakNext);
    if (c0 == 'N' && w.size() > 1 && IsOneOf(w[1], "FGXN")) {
      return one_char(Tok::kWeakNext);
    }
    if (!IsOneOf(c0, "FGX") || (w.size() > 1 && IsDigit(w[1]))) {
      return whole(Tok::kAtom);
    }
    const Tok letter = c0 == 'F'   ? Tok::kFinally
                       : c0 == 'G' ? Tok::kGlobally
                                   : Tok::kNext;
    if (w.size() == 1) {
      // `X[...]`, `F [...]`: bounded sugar. `X[]` is left to lex as X, G.
      std::size_t q = pos_ + 1;
      while (q < text_.size() && IsBlank(text_[q])) ++q;
      if (q < text_.size() && text_[q] == '[' && text_.substr(q, 2) != "[]") {
        return ScanBracket(tok, c0, q);
      }
    }
    return one_char(letter);
  }

  static Tok BinaryOf(char c) {
    switch (c) {
      case 'M':
        return Tok::kStrongRelease;
      case 'R':
      case 'V':
        return Tok::kRelease;
      case 'U':
        return Tok::kUntil;
      default:
        return Tok::kWeakUntil;
    }
  }

  // Parses `[n]`, `[n!]`, `[!]` (X) or `[n:m]`, `[n:m!]` (F, G) at `q`.
  Result<void> ScanBracket(Token& tok, char letter, std::size_t q) {
    const std::string name(1, letter);
    auto skip = [&] {
      while (q < text_.size() && IsBlank(text_[q])) ++q;
    };
    auto number = [&](std::uint32_t* value) -> Result<bool> {
      if (q >= text_.size() || !IsDigit(text_[q])) return false;
      const std::size_t start = q;
      std::uint64_t v = 0;
      while (q < text_.size() && IsDigit(text_[q])) {
        v = std::min<std::uint64_t>(v * 10 + (text_[q] - '0'), kMaxBound + 1);
        ++q;
      }
      if (v > kMaxBound) {
        return Fail("bad_bound",
                    "bound " + std::string(text_.substr(start, q - start)) +
                        " exceeds " + std::to_string(kMaxBound),
                    start, q);
      }
      *value = static_cast<std::uint32_t>(v);
      return true;
    };
    auto close = [&](bool* strong) -> bool {
      skip();
      if (text_.substr(q, 2) == "!]") {
        *strong = true;
        q += 2;
        return true;
      }
      if (q < text_.size() && text_[q] == ']') {
        ++q;
        return true;
      }
      return false;
    };
    auto missing = [&] {
      return Fail("bad_bound", "missing closing bracket for " + name + "[.]",
                  pos_, std::max(q, pos_ + 1));
    };

    Bound& b = tok.bound;
    b.letter = letter == 'F'   ? Op::kFinally
               : letter == 'G' ? Op::kGlobally
                               : Op::kNext;
    ++q;  // '['
    skip();
    auto lo = number(&b.lo);
    if (!lo) return tl::unexpected(lo.error());
    skip();
    bool has_sep = false;
    for (std::string_view sep : {"..", ":", ",", "to"}) {
      if (text_.substr(q, sep.size()) == sep) {
        has_sep = true;
        q += sep.size();
        break;
      }
    }
    if (has_sep) {
      skip();
      auto hi = number(&b.hi);
      if (!hi) return tl::unexpected(hi.error());
      if (!*hi) {
        b.unbounded = true;
        if (text_.substr(q, 1) == "$") {
          q += 1;
        } else if (text_.substr(q, 3) == "inf") {
          q += 3;
        }
      }
    }
    if (!close(&b.strong)) return missing();
    tok.kind = Tok::kBounded;
    tok.end = q;
    const std::string shown = name + (b.strong ? "[n:m!]" : "[n:m]");
    if (letter == 'X') {
      if (has_sep) {
        return Fail(
            "bad_bound",
            name + (b.strong ? "[n!]" : "[n]") + " expects one parameter",
            tok.begin, tok.end);
      }
      if (!*lo) {
        if (!b.strong) return missing();
        tok.kind = Tok::kNext;  // X[!]: the strong next, our plain X
      }
      return {};
    }
    if (!has_sep) {
      return Fail("bad_bound", shown + " expects two parameters", tok.begin,
                  tok.end);
    }
    if (!b.unbounded && b.hi < b.lo) std::swap(b.lo, b.hi);
    return {};
  }

  std::string_view text_;
  std::size_t pos_{0};
  bool after_operand_{false};
};

bool IsPrefixOp(Tok t) {
  return t == Tok::kNot || t == Tok::kNext || t == Tok::kWeakNext ||
         t == Tok::kFinally || t == Tok::kGlobally || t == Tok::kBounded;
}

bool IsBinaryOp(Tok t) {
  return t >= Tok::kImplies && t <= Tok::kStrongRelease;
}

// Binding strength of binary operators (higher binds tighter).
int Precedence(Tok t) {
  switch (t) {
    case Tok::kImplies:
    case Tok::kEquiv:
      return 1;
    case Tok::kOr:
      return 2;
    case Tok::kXor:
      return 3;
    case Tok::kAnd:
      return 4;
    case Tok::kStar:
      return 5;
    default:
      return 6;  // U W R M
  }
}

bool IsRightAssoc(Tok t) {
  return t == Tok::kImplies || t == Tok::kEquiv || Precedence(t) == 6;
}

bool IsNary(Tok t) {
  return t == Tok::kAnd || t == Tok::kStar || t == Tok::kOr;
}

std::string Describe(std::string_view text, const Token& tok) {
  switch (tok.kind) {
    case Tok::kEnd:
      return "end of formula";
    case Tok::kAtom:
      return "atomic proposition \"" + tok.name + "\"";
    default:
      return "'" + std::string(text.substr(tok.begin, tok.end - tok.begin)) +
             "'";
  }
}

tl::unexpected<Error> TooDeep(std::uint32_t max_depth, std::size_t begin,
                              std::size_t end) {
  return Fail(
      "too_deep",
      "formula nested deeper than " + std::to_string(max_depth) + " levels",
      begin, end);
}

// The operand stack of both parsers. The operands of `&` and `|` stay a
// pending list until something else uses them, so chains like
// `a & (b & (c & ...))` or prefix `& a & b & c ...` are flattened and sorted
// once, in linear time, instead of by the factory at every level.
class OperandStack {
 public:
  OperandStack(FormulaFactory& factory, std::uint32_t max_depth)
      : factory_(factory), max_depth_(max_depth) {}

  [[nodiscard]] std::size_t size() const { return items_.size(); }

  void Push(Formula f) { items_.push_back(Item{f, Op::kAnd, {}, 0, 0}); }

  // Pops the top operand, building it if pending.
  Result<Formula> Pop() {
    Item item = std::move(items_.back());
    items_.pop_back();
    return Build(item);
  }

  // Replaces the top `arity` operands (left to right from the bottom, or
  // from the top if `reversed`) by `op` over them; [begin, end) locates op.
  Result<void> Apply(Op op, std::size_t arity, bool reversed, std::size_t begin,
                     std::size_t end) {
    std::vector<Item> taken(std::make_move_iterator(items_.end() - arity),
                            std::make_move_iterator(items_.end()));
    items_.resize(items_.size() - arity);
    if (reversed) std::reverse(taken.begin(), taken.end());
    if (op == Op::kAnd || op == Op::kOr) {
      // Extend the largest pending list of the same operator.
      Item* base = nullptr;
      for (Item& item : taken) {
        if (!item.built && item.op == op &&
            (base == nullptr || item.args.size() > base->args.size())) {
          base = &item;
        }
      }
      Item merged{Formula(), op, {}, begin, end};
      if (base != nullptr) merged.args = std::move(base->args);
      for (Item& item : taken) {
        if (&item == base) continue;
        if (!item.built && item.op == op) {
          merged.args.insert(merged.args.end(), item.args.begin(),
                             item.args.end());
          continue;
        }
        auto f = Build(item);
        if (!f) return tl::unexpected(f.error());
        merged.args.push_back(*f);
      }
      items_.push_back(std::move(merged));
      return {};
    }
    std::vector<Formula> args;
    for (Item& item : taken) {
      auto f = Build(item);
      if (!f) return tl::unexpected(f.error());
      args.push_back(*f);
    }
    auto made = Check(factory_.Make(op, std::move(args)), begin, end);
    if (!made) return tl::unexpected(made.error());
    Push(*made);
    return {};
  }

  Result<Formula> Check(Formula f, std::size_t begin, std::size_t end) const {
    if (f.height() > max_depth_) return TooDeep(max_depth_, begin, end);
    return f;
  }

 private:
  struct Item {
    Formula built;  // null while pending
    Op op{Op::kAnd};
    std::vector<Formula> args;
    std::size_t begin{0};
    std::size_t end{0};
  };

  Result<Formula> Build(Item& item) {
    if (item.built) return item.built;
    return Check(factory_.Make(item.op, std::move(item.args)), item.begin,
                 item.end);
  }

  FormulaFactory& factory_;
  std::uint32_t max_depth_;
  std::vector<Item> items_;
};

// The formula operator of a (non-bounded) operator token.
Op OpOf(Tok t) {
  switch (t) {
    case Tok::kNot:
      return Op::kNot;
    case Tok::kNext:
      return Op::kNext;
    case Tok::kWeakNext:
      return Op::kWeakNext;
    case Tok::kFinally:
      return Op::kFinally;
    case Tok::kGlobally:
      return Op::kGlobally;
    case Tok::kImplies:
      return Op::kImplies;
    case Tok::kEquiv:
      return Op::kEquiv;
    case Tok::kOr:
      return Op::kOr;
    case Tok::kXor:
      return Op::kXor;
    case Tok::kAnd:
    case Tok::kStar:
      return Op::kAnd;
    case Tok::kUntil:
      return Op::kUntil;
    case Tok::kWeakUntil:
      return Op::kWeakUntil;
    case Tok::kRelease:
      return Op::kRelease;
    default:
      return Op::kStrongRelease;
  }
}

// An operator waiting for its operands (or an open parenthesis).
struct PendingOp {
  Tok kind;
  std::size_t begin;
  std::size_t end;
  Bound bound;
  std::size_t arity{2};  // n-ary & and |: a chain is built with one call
};

// Operator-precedence (shunting-yard) parser with explicit stacks: no
// recursion on the input, and the stacks are bounded by 2 * max_depth.
class InfixParser {
 public:
  InfixParser(FormulaFactory& factory, std::string_view text,
              const ParseOptions& options)
      : factory_(factory),
        text_(text),
        options_(options),
        lexer_(text),
        operands_(factory, options.max_depth) {}

  Result<Formula> Parse() {
    bool expect_operand = true;
    bool seen_token = false;
    while (true) {
      auto next = lexer_.Next();
      if (!next) return tl::unexpected(next.error());
      Token& tok = *next;
      if (expect_operand) {
        if (tok.kind == Tok::kEnd && !seen_token) {
          return Fail("empty", "empty input", tok.begin, tok.end);
        }
        seen_token = true;
        if (tok.kind == Tok::kAtom) {
          operands_.Push(factory_.Atom(tok.name));
          expect_operand = false;
        } else if (tok.kind == Tok::kTrue || tok.kind == Tok::kFalse) {
          operands_.Push(factory_.Constant(tok.kind == Tok::kTrue));
          expect_operand = false;
        } else if (IsPrefixOp(tok.kind) || tok.kind == Tok::kLParen) {
          if (auto pushed = Push(tok); !pushed) {
            return tl::unexpected(pushed.error());
          }
        } else {
          return MissingOperand(tok);
        }
        continue;
      }
      if (IsBinaryOp(tok.kind)) {
        if (auto r = ReduceFor(tok.kind); !r) return tl::unexpected(r.error());
        if (IsNary(tok.kind) && !ops_.empty() && ops_.back().kind == tok.kind) {
          ++ops_.back().arity;
        } else if (auto pushed = Push(tok); !pushed) {
          return tl::unexpected(pushed.error());
        }
        expect_operand = true;
      } else if (tok.kind == Tok::kPostNot) {
        // Binds tighter than any prefix operator: applies to the operand
        // just read (an atom, a constant or a parenthesised formula).
        auto f = operands_.Pop();
        if (f) f = operands_.Check(factory_.Not(*f), tok.begin, tok.end);
        if (!f) return tl::unexpected(f.error());
        operands_.Push(*f);
      } else if (tok.kind == Tok::kPostId) {
        // `a=1` is just `a`.
      } else if (tok.kind == Tok::kRParen) {
        if (auto r = ReduceToParen(); !r) return tl::unexpected(r.error());
        if (ops_.empty()) {
          return Fail("unmatched_parenthesis", "unmatched ')'", tok.begin,
                      tok.end);
        }
        ops_.pop_back();
        --open_parens_;
      } else if (tok.kind == Tok::kEnd) {
        if (auto r = ReduceToParen(); !r) return tl::unexpected(r.error());
        if (!ops_.empty()) {
          return Fail("unclosed_parenthesis", "unclosed '('", ops_.back().begin,
                      ops_.back().end);
        }
        break;
      } else {
        return Fail("unexpected_token", "unexpected " + Describe(text_, tok),
                    tok.begin, tok.end);
      }
    }
    SELP_DEMAND(operands_.size() == 1);
    return operands_.Pop();
  }

 private:
  // Pending operators are the nesting of the formula as written (before
  // simplification), parentheses that of the text; each is bounded by
  // max_depth, so the stacks are too.
  Result<void> Push(const Token& tok) {
    std::size_t& depth =
        tok.kind == Tok::kLParen ? open_parens_ : pending_operators_;
    if (depth >= options_.max_depth) {
      return TooDeep(options_.max_depth, tok.begin, tok.end);
    }
    ++depth;
    ops_.push_back(PendingOp{tok.kind, tok.begin, tok.end, tok.bound});
    return {};
  }

  tl::unexpected<Error> MissingOperand(const Token& tok) const {
    if (tok.kind == Tok::kEnd) {
      std::string detail = "unexpected end of formula";
      if (!ops_.empty() && ops_.back().kind != Tok::kLParen) {
        detail += ", missing operand for '" + OpText(ops_.back()) + "'";
      }
      return Fail("unexpected_end", detail, tok.begin, tok.end);
    }
    if (!ops_.empty() && ops_.back().kind != Tok::kLParen) {
      return Fail("missing_operand",
                  "missing operand for '" + OpText(ops_.back()) + "' before " +
                      Describe(text_, tok),
                  tok.begin, tok.end);
    }
    return Fail("unexpected_token", "unexpected " + Describe(text_, tok),
                tok.begin, tok.end);
  }

  std::string OpText(const PendingOp& op) const {
    return std::string(text_.substr(op.begin, op.end - op.begin));
  }

  // Before pushing binary `incoming`: reduces the prefix operators and the
  // binary ones that bind at least as tightly (strictly, if right-assoc).
  Result<void> ReduceFor(Tok incoming) {
    const int p = Precedence(incoming);
    while (!ops_.empty() && ops_.back().kind != Tok::kLParen) {
      const PendingOp& top = ops_.back();
      if (!IsPrefixOp(top.kind)) {
        const int q = Precedence(top.kind);
        if (q < p) break;
        // Equal strength: right-assoc operators wait, and an n-ary chain
        // (`a & b & c`) grows instead of nesting.
        if (q == p && (IsRightAssoc(incoming) ||
                       (IsNary(incoming) && top.kind == incoming))) {
          break;
        }
      }
      if (auto r = ReduceTop(); !r) return r;
    }
    return {};
  }

  Result<void> ReduceToParen() {
    while (!ops_.empty() && ops_.back().kind != Tok::kLParen) {
      if (auto r = ReduceTop(); !r) return r;
    }
    return {};
  }

  Result<void> ReduceTop() {
    const PendingOp op = ops_.back();
    ops_.pop_back();
    --pending_operators_;
    if (op.kind == Tok::kBounded) {
      auto f = operands_.Pop();
      if (f) f = Expand(op, *f);
      if (!f) return tl::unexpected(f.error());
      operands_.Push(*f);
      return {};
    }
    const std::size_t arity = IsPrefixOp(op.kind) ? 1
                              : IsNary(op.kind)   ? op.arity
                                                  : 2;
    return operands_.Apply(OpOf(op.kind), arity, false, op.begin, op.end);
  }

  // Expands the bounded sugar (X is the strong next, N the weak one):
  // X[n] f = X^n f; F[n:m] f = X^n (f | X(f | ... X f)); G[n:m] f =
  // N^n (f & N(f & ... N f)), with X instead of N for G[n:m!];
  // F[n:] f = X^n F f; G[n:] f = N^n G f (X^n G f when strong).
  Result<Formula> Expand(const PendingOp& op, Formula f) {
    const Bound& b = op.bound;
    const bool weak = b.letter == Op::kGlobally && !b.strong;
    auto step = [&](Formula h) { return operands_.Check(h, op.begin, op.end); };
    auto next = [&](Formula h) {
      return step(weak ? factory_.WeakNext(h) : factory_.Next(h));
    };
    Formula g = f;
    if (b.letter == Op::kNext) {
      // Only the n nexts below.
    } else if (b.unbounded) {
      auto r = step(b.letter == Op::kFinally ? factory_.Finally(f)
                                             : factory_.Globally(f));
      if (!r) return r;
      g = *r;
    } else {
      for (std::uint32_t i = b.lo; i < b.hi; ++i) {
        auto r = next(g);
        if (r) {
          r = step(b.letter == Op::kFinally ? factory_.Or(f, *r)
                                            : factory_.And(f, *r));
        }
        if (!r) return r;
        g = *r;
      }
    }
    for (std::uint32_t i = 0; i < b.lo; ++i) {
      auto r = next(g);
      if (!r) return r;
      g = *r;
    }
    return g;
  }

  FormulaFactory& factory_;
  std::string_view text_;
  const ParseOptions& options_;
  Lexer lexer_;
  OperandStack operands_;
  std::vector<PendingOp> ops_;
  std::size_t open_parens_{0};
  std::size_t pending_operators_{0};
};

// Lang2LTL / SELP prefix notation: `& F a F b`, `U ! b a`, `G i a X b`.
struct PrefixToken {
  Op op;  // kAtom, kTrue, kFalse or an operator
  std::size_t begin;
  std::size_t end;
  std::string name;
};

std::size_t Arity(Op op) {
  switch (op) {
    case Op::kAtom:
    case Op::kTrue:
    case Op::kFalse:
      return 0;
    case Op::kNot:
    case Op::kNext:
    case Op::kWeakNext:
    case Op::kFinally:
    case Op::kGlobally:
      return 1;
    default:
      return 2;
  }
}

Op PrefixLetter(char c) {
  switch (c) {
    case 'F':
      return Op::kFinally;
    case 'G':
      return Op::kGlobally;
    case 'X':
      return Op::kNext;
    case 'N':
      return Op::kWeakNext;
    case 'U':
      return Op::kUntil;
    case 'W':
      return Op::kWeakUntil;
    case 'R':
      return Op::kRelease;
    default:
      return Op::kStrongRelease;  // M
  }
}

Result<std::vector<PrefixToken>> LexPrefix(std::string_view text) {
  std::vector<PrefixToken> tokens;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const char c = text[pos];
    if (IsBlank(c)) {
      ++pos;
      continue;
    }
    // `&`, `|`, `!` are tokens even when glued to a word (`U!`, `&!`, `!a`).
    if (c == '&' || c == '|' || c == '!') {
      const Op op = c == '&' ? Op::kAnd : c == '|' ? Op::kOr : Op::kNot;
      tokens.push_back({op, pos, pos + 1, ""});
      ++pos;
      continue;
    }
    if (c == '"') {
      std::size_t end = 0;
      auto name = ReadQuoted(text, pos, &end);
      if (!name) return tl::unexpected(name.error());
      tokens.push_back({Op::kAtom, pos, end, std::move(*name)});
      pos = end;
      continue;
    }
    std::size_t end = pos;
    while (end < text.size() && !IsBlank(text[end]) &&
           !IsOneOf(text[end], "&|!\"")) {
      ++end;
    }
    const std::string_view w = text.substr(pos, end - pos);
    if (w.find_first_not_of("FGXUWRMN") == std::string_view::npos) {
      for (std::size_t i = 0; i < w.size(); ++i) {
        tokens.push_back({PrefixLetter(w[i]), pos + i, pos + i + 1, ""});
      }
    } else if (w == "i" || w == "e") {
      tokens.push_back({w == "i" ? Op::kImplies : Op::kEquiv, pos, end, ""});
    } else if (w == "1" || EqualsIgnoreCase(w, "true")) {
      tokens.push_back({Op::kTrue, pos, end, ""});
    } else if (w == "0" || EqualsIgnoreCase(w, "false")) {
      tokens.push_back({Op::kFalse, pos, end, ""});
    } else if (MatchesAtomRule(w) && w != "xor" && w != "V") {
      // (`xor` and `V` are infix operators: not atoms in either syntax.)
      tokens.push_back({Op::kAtom, pos, end, std::string(w)});
    } else {
      for (std::size_t i = 0; i < w.size(); ++i) {
        if (!IsWordChar(w[i])) {
          const std::size_t len = std::min(
              Utf8Length(static_cast<unsigned char>(w[i])), w.size() - i);
          return Fail(
              "invalid_character",
              "invalid character '" + std::string(w.substr(i, len)) + "'",
              pos + i, pos + i + len);
        }
      }
      return Fail("unexpected_token",
                  "'" + std::string(w) +
                      "' is neither an operator nor an atomic proposition",
                  pos, end);
    }
    pos = end;
  }
  return tokens;
}

Result<Formula> ParsePrefix(FormulaFactory& factory, std::string_view text,
                            const ParseOptions& options) {
  auto lexed = LexPrefix(text);
  if (!lexed) return tl::unexpected(lexed.error());
  const std::vector<PrefixToken>& tokens = *lexed;
  if (tokens.empty()) return Fail("empty", "empty input", 0, text.size());

  // Left to right: check arities (for precise error locations) and bound the
  // nesting. `open` holds the operand slots still missing per operator.
  std::vector<std::size_t> open;
  for (std::size_t k = 0; k < tokens.size(); ++k) {
    const PrefixToken& t = tokens[k];
    if (k > 0 && open.empty()) {
      return Fail("unexpected_token",
                  "unexpected '" +
                      std::string(text.substr(t.begin, t.end - t.begin)) +
                      "' after a complete formula",
                  t.begin, t.end);
    }
    if (Arity(t.op) > 0) {
      if (open.size() >= options.max_depth) {
        return TooDeep(options.max_depth, t.begin, t.end);
      }
      open.push_back(Arity(t.op));
      continue;
    }
    // An operand completes operators, each of which fills its parent's slot.
    while (!open.empty() && --open.back() == 0) open.pop_back();
  }
  if (!open.empty()) {
    return Fail("unexpected_end", "unexpected end of formula, missing operand",
                text.size(), text.size());
  }

  // Right to left with an operand stack.
  OperandStack stack(factory, options.max_depth);
  for (std::size_t k = tokens.size(); k-- > 0;) {
    const PrefixToken& t = tokens[k];
    if (t.op == Op::kAtom) {
      stack.Push(factory.Atom(t.name));
    } else if (t.op == Op::kTrue || t.op == Op::kFalse) {
      stack.Push(factory.Constant(t.op == Op::kTrue));
    } else if (auto r = stack.Apply(t.op, Arity(t.op), true, t.begin, t.end);
               !r) {
      return tl::unexpected(r.error());
    }
  }
  SELP_DEMAND(stack.size() == 1);
  return stack.Pop();
}

// No caller may be handed a formula whose text is exponentially long: nested
// bounded operators (`G[:500] G[:500] G[:500] a`) share subformulas and
// print to gigabytes.
Result<Formula> PrintsWithin(Result<Formula> parsed, std::string_view text,
                             const ParseOptions& options) {
  if (!parsed || ToStringWithin(*parsed, options.max_printed_length)) {
    return parsed;
  }
  return Fail("too_long",
              "the formula, its bounded operators expanded, prints to more "
              "than the limit of " +
                  std::to_string(options.max_printed_length) + " bytes",
              0, text.size());
}

Result<Formula> ParseText(FormulaFactory& factory, std::string_view text,
                          const ParseOptions& options) {
  switch (options.syntax) {
    case Syntax::kInfix:
      return InfixParser(factory, text, options).Parse();
    case Syntax::kPrefix:
      return ParsePrefix(factory, text, options);
    case Syntax::kAuto:
      break;
  }
  auto infix = InfixParser(factory, text, options).Parse();
  // A formula too deep for infix is not retried as prefix.
  if (infix || infix.error().reason == "ltl.parse.too_deep") return infix;
  if (auto prefix = ParsePrefix(factory, text, options)) return prefix;
  return infix;
}

}  // namespace

Result<Formula> ParseFormula(FormulaFactory& factory, std::string_view text,
                             const ParseOptions& options) {
  if (text.size() > options.max_length) {
    return Fail("too_long",
                "input of " + std::to_string(text.size()) +
                    " bytes exceeds the limit of " +
                    std::to_string(options.max_length),
                options.max_length, text.size());
  }
  return PrintsWithin(ParseText(factory, text, options), text, options);
}

}  // namespace selp::ltl
