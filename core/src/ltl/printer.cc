#include "selp/ltl/printer.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace selp::ltl {
namespace {

bool IsWordChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
         (c >= '0' && c <= '9') || c == '_' || c == '.';
}

bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (x != b[i]) return false;
  }
  return true;
}

// Binary and n-ary operators (the ones Spot parenthesises as operands).
bool IsBinaryLike(Formula f) { return f.num_children() >= 2; }

void AppendQuoted(std::string& out, std::string_view name) {
  out += '"';
  for (char c : name) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  out += '"';
}

// One step of the output: either literal text or a formula to expand.
struct Piece {
  Formula f;              // null for text
  std::string_view text;  // literal text (static storage)
  bool quote{false};      // atom: force double quotes
};

// Prints with an explicit stack of pieces, so deep formulas cannot overflow
// the call stack. Each node pushes its pieces in reverse order.
class Printer {
 public:
  // Printing stops once the text is longer than `max_bytes`: a formula with
  // shared subformulas can print to text exponentially longer than itself.
  Printer(PrintStyle style, std::size_t max_bytes)
      : style_(style), max_bytes_(max_bytes) {}

  std::optional<std::string> Print(Formula f) {
    todo_.push_back({f, {}, false});
    while (!todo_.empty()) {
      if (out_.size() > max_bytes_) return std::nullopt;
      const Piece p = todo_.back();
      todo_.pop_back();
      if (p.f.is_null()) {
        Emit(p.text);
      } else if (style_ == PrintStyle::kLbt) {
        ExpandLbt(p.f);
      } else if (style_ == PrintStyle::kSpin) {
        ExpandSpin(p.f);
      } else {
        ExpandInfix(p.f, p.quote);
      }
    }
    return std::move(out_);
  }

 private:
  void Emit(std::string_view text) {
    // lbt tokens are separated by single spaces.
    if (style_ == PrintStyle::kLbt && !out_.empty()) out_ += ' ';
    out_ += text;
  }

  // Pushes `seq` so that it comes out in order.
  void Push(std::vector<Piece>& seq) {
    todo_.insert(todo_.end(), seq.rbegin(), seq.rend());
    seq.clear();
  }
  static Piece Lit(std::string_view text) { return {Formula(), text, false}; }
  static Piece Sub(Formula f, bool quote = false) { return {f, {}, quote}; }

  // Operand `f`, in parentheses if `paren`.
  void Operand(Formula f, bool paren, bool quote = false) {
    if (paren) seq_.push_back(Lit("("));
    seq_.push_back(Sub(f, quote));
    if (paren) seq_.push_back(Lit(")"));
  }

  void Atom(std::string_view name, bool quote) {
    if (!quote && IsBareAtom(name)) {
      out_ += name;
    } else {
      AppendQuoted(out_, name);
    }
  }

  // kSpot and kFullParens. kSpot follows Spot's printer: unary operators
  // are glued to their operand (`!a`, `GFa`, `X!b`), and every operand that
  // is itself a binary or n-ary operator is parenthesised, precedence
  // notwithstanding (`c | (a & b)`, `a U (b U c)`), which is what Spot does.
  // The weak next is written `N` then a space (`N a`, `N Fa`, `N !a`), or
  // `N(...)` when its operand needs parentheses, because `Na` would be an
  // atom. Constants under X and N are parenthesised (`X(1)`), since `X1` is
  // an atom. kFullParens puts every operand in parentheses (`(a) & (b)`,
  // `X(a)`), like `ltlfilt -p`.
  void ExpandInfix(Formula f, bool quote) {
    const bool full = style_ == PrintStyle::kFullParens;
    switch (f.op()) {
      case Op::kTrue:
        out_ += '1';
        return;
      case Op::kFalse:
        out_ += '0';
        return;
      case Op::kAtom:
        Atom(f.name(), quote);
        return;
      case Op::kNot:
      case Op::kNext:
      case Op::kFinally:
      case Op::kGlobally: {
        const Formula c = f.child(0);
        seq_.push_back(Lit(f.op() == Op::kNot       ? "!"
                           : f.op() == Op::kNext    ? "X"
                           : f.op() == Op::kFinally ? "F"
                                                    : "G"));
        // `F` glued to the atom `alse` would read `False`, a constant.
        const bool alse = !full && f.op() == Op::kFinally &&
                          c.op() == Op::kAtom &&
                          EqualsIgnoreCase(c.name(), "alse");
        Operand(c, full || IsBinaryLike(c) || c.is_constant(), alse);
        break;
      }
      case Op::kWeakNext: {
        const Formula c = f.child(0);
        const bool paren = full || IsBinaryLike(c) || c.is_constant();
        seq_.push_back(Lit(paren ? "N" : "N "));
        Operand(c, paren);
        break;
      }
      default: {
        const std::string_view sep = BinarySeparator(f.op());
        for (std::size_t i = 0; i < f.num_children(); ++i) {
          if (i > 0) seq_.push_back(Lit(sep));
          Operand(f.child(i), full || IsBinaryLike(f.child(i)));
        }
        break;
      }
    }
    Push(seq_);
  }

  static std::string_view BinarySeparator(Op op) {
    switch (op) {
      case Op::kAnd:
        return " & ";
      case Op::kOr:
        return " | ";
      case Op::kXor:
        return " xor ";
      case Op::kImplies:
        return " -> ";
      case Op::kEquiv:
        return " <-> ";
      case Op::kUntil:
        return " U ";
      case Op::kRelease:
        return " R ";
      case Op::kWeakUntil:
        return " W ";
      default:
        return " M ";
    }
  }

  // Spin: every operand parenthesised; W, M and xor rewritten; R is V; both
  // nexts are X (spin has infinite traces only).
  void ExpandSpin(Formula f) {
    auto unary = [&](std::string_view op, Formula c) {
      seq_.push_back(Lit(op));
      Operand(c, true);
    };
    auto binary = [&](Formula a, std::string_view op, Formula b) {
      Operand(a, true);
      seq_.push_back(Lit(op));
      Operand(b, true);
    };
    switch (f.op()) {
      case Op::kTrue:
        out_ += "true";
        return;
      case Op::kFalse:
        out_ += "false";
        return;
      case Op::kAtom:
        out_ += f.name();
        return;
      case Op::kNot:
        unary("!", f.child(0));
        break;
      case Op::kNext:
      case Op::kWeakNext:
        unary("X", f.child(0));
        break;
      case Op::kFinally:
        unary("<>", f.child(0));
        break;
      case Op::kGlobally:
        unary("[]", f.child(0));
        break;
      case Op::kAnd:
      case Op::kOr:
        for (std::size_t i = 0; i < f.num_children(); ++i) {
          if (i > 0) seq_.push_back(Lit(f.op() == Op::kAnd ? " && " : " || "));
          Operand(f.child(i), true);
        }
        break;
      case Op::kXor:  // !((a) <-> (b))
        seq_.push_back(Lit("!("));
        binary(f.child(0), " <-> ", f.child(1));
        seq_.push_back(Lit(")"));
        break;
      case Op::kImplies:
        binary(f.child(0), " -> ", f.child(1));
        break;
      case Op::kEquiv:
        binary(f.child(0), " <-> ", f.child(1));
        break;
      case Op::kUntil:
        binary(f.child(0), " U ", f.child(1));
        break;
      case Op::kRelease:
        binary(f.child(0), " V ", f.child(1));
        break;
      case Op::kWeakUntil:  // ((a) U (b)) || [](a)
        seq_.push_back(Lit("("));
        binary(f.child(0), " U ", f.child(1));
        seq_.push_back(Lit(") || "));
        unary("[]", f.child(0));
        break;
      case Op::kStrongRelease:  // (b) U ((a) && (b))
        Operand(f.child(1), true);
        seq_.push_back(Lit(" U ("));
        binary(f.child(0), " && ", f.child(1));
        seq_.push_back(Lit(")"));
        break;
    }
    Push(seq_);
  }

  // lbt prefix: n-ary operators as left-nested binary ones (`& & a b c`),
  // W and M rewritten with U, R is V, both nexts are X. Atoms as they are.
  void ExpandLbt(Formula f) {
    switch (f.op()) {
      case Op::kTrue:
        Emit("t");
        return;
      case Op::kFalse:
        Emit("f");
        return;
      case Op::kAtom:
        Emit(f.name());
        return;
      case Op::kWeakUntil:  // | U a b G a
        seq_ = {Lit("|"),        Lit("U"), Sub(f.child(0)),
                Sub(f.child(1)), Lit("G"), Sub(f.child(0))};
        break;
      case Op::kStrongRelease:  // U b & a b
        seq_ = {Lit("U"), Sub(f.child(1)), Lit("&"), Sub(f.child(0)),
                Sub(f.child(1))};
        break;
      default: {
        const std::string_view op = LbtOperator(f.op());
        for (std::size_t i = 1; i < std::max<std::size_t>(f.num_children(), 2);
             ++i) {
          seq_.push_back(Lit(op));
        }
        for (Formula c : f.children()) seq_.push_back(Sub(c));
        break;
      }
    }
    Push(seq_);
  }

  static std::string_view LbtOperator(Op op) {
    switch (op) {
      case Op::kNot:
        return "!";
      case Op::kAnd:
        return "&";
      case Op::kOr:
        return "|";
      case Op::kXor:
        return "^";
      case Op::kImplies:
        return "i";
      case Op::kEquiv:
        return "e";
      case Op::kNext:
      case Op::kWeakNext:
        return "X";
      case Op::kFinally:
        return "F";
      case Op::kGlobally:
        return "G";
      case Op::kUntil:
        return "U";
      default:
        return "V";  // R
    }
  }

  PrintStyle style_;
  std::size_t max_bytes_;
  std::string out_;
  std::vector<Piece> todo_;
  std::vector<Piece> seq_;
};

}  // namespace

bool IsBareAtom(std::string_view name) {
  if (name.empty()) return false;
  for (char c : name) {
    if (!IsWordChar(c)) return false;
  }
  const char c0 = name[0];
  if (c0 >= '0' && c0 <= '9') return false;
  // Like Spot, quote every atom starting with F, G or X: most of them would
  // re-lex as operators (`GFa`), the others (`X0`) would read ambiguously.
  if (c0 == 'F' || c0 == 'G' || c0 == 'X') return false;
  if (EqualsIgnoreCase(name, "true") || EqualsIgnoreCase(name, "false")) {
    return false;
  }
  if (name == "xor" || name == "N" || name == "WX") return false;
  if (name.size() == 1 &&
      std::string_view("MRUVW").find(c0) != std::string_view::npos) {
    return false;
  }
  // `NFa`, `NXa`, `NNa` lex as a weak next.
  if (c0 == 'N' && name.size() > 1 &&
      std::string_view("FGXN").find(name[1]) != std::string_view::npos) {
    return false;
  }
  return true;
}

std::string ToString(Formula f, PrintStyle style) {
  return *Printer(style, std::numeric_limits<std::size_t>::max()).Print(f);
}

std::optional<std::string> ToStringWithin(Formula f, std::size_t max_bytes,
                                          PrintStyle style) {
  auto text = Printer(style, max_bytes).Print(f);
  if (text && text->size() > max_bytes) return std::nullopt;
  return text;
}

}  // namespace selp::ltl
