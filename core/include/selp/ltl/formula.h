/// @file
/// LTL / LTLf formulas: immutable, hash-consed nodes owned by a
/// FormulaFactory. Structurally equal formulas built by one factory share one
/// node, so equality and hashing are O(1). N-ary `&` and `|` are flattened,
/// sorted in a deterministic structural order and deduplicated, and Spot's
/// trivial identities are applied at construction (adapted to the project's
/// convention that `X` is the strong next and `N` the weak next).
/// Depends on common/ only.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

namespace selp::ltl {

/// Operators. Constants and atoms are leaves; X (strong next), N (weak next),
/// F, G and ! are unary; &, | are n-ary (≥ 2 children); the rest binary.
enum class Op : std::uint8_t {
  kFalse,
  kTrue,
  kAtom,
  kNot,
  kAnd,
  kOr,
  kXor,
  kImplies,
  kEquiv,
  kNext,      // X, X[!]: strong next (a next step exists and ...)
  kWeakNext,  // N, WX: weak next (no next step, or ...)
  kFinally,
  kGlobally,
  kUntil,
  kRelease,
  kWeakUntil,
  kStrongRelease,
};

/// Short operator name for diagnostics ("and", "until", ...).
std::string_view OpName(Op op);

struct FormulaNode;

/// A handle to an interned formula node. Cheap to copy; valid as long as the
/// factory that made it. A default-constructed Formula is null.
class Formula {
 public:
  Formula() = default;

  [[nodiscard]] Op op() const;
  [[nodiscard]] std::span<const Formula> children() const;
  [[nodiscard]] Formula child(std::size_t i) const { return children()[i]; }
  [[nodiscard]] std::size_t num_children() const { return children().size(); }
  /// The proposition name of an atom (empty for other nodes).
  [[nodiscard]] const std::string& name() const;
  /// Unique per node within its factory, in creation order.
  [[nodiscard]] std::uint32_t id() const;
  /// Structural hash: equal for structurally equal formulas of any factory.
  [[nodiscard]] std::uint64_t hash() const;
  /// 1 for leaves, 1 + max child height otherwise.
  [[nodiscard]] std::uint32_t height() const;
  /// True if no temporal operator occurs in the formula.
  [[nodiscard]] bool is_boolean() const;
  [[nodiscard]] bool is_constant() const {
    return op() == Op::kTrue || op() == Op::kFalse;
  }
  [[nodiscard]] bool is_null() const { return node_ == nullptr; }
  explicit operator bool() const { return node_ != nullptr; }

  friend bool operator==(Formula a, Formula b) { return a.node_ == b.node_; }
  const FormulaNode* node() const { return node_; }

 private:
  friend class FormulaFactory;
  explicit Formula(const FormulaNode* node) : node_(node) {}
  const FormulaNode* node_{nullptr};
};

/// The node layout; treat as private to ltl/.
struct FormulaNode {
  Op op;
  bool boolean;
  std::uint32_t id;
  std::uint32_t height;
  std::uint64_t hash;
  std::string name;
  std::vector<Formula> children;
};

inline Op Formula::op() const { return node_->op; }
inline std::span<const Formula> Formula::children() const {
  return node_->children;
}
inline const std::string& Formula::name() const { return node_->name; }
inline std::uint32_t Formula::id() const { return node_->id; }
inline std::uint64_t Formula::hash() const { return node_->hash; }
inline std::uint32_t Formula::height() const { return node_->height; }
inline bool Formula::is_boolean() const { return node_->boolean; }

/// Deterministic total order used to sort n-ary operands: literals first,
/// then other Boolean formulas, then temporal ones; ties broken structurally
/// (operator, atom name, children). Independent of creation order.
int CompareFormulas(Formula a, Formula b);

struct FormulaHash {
  std::size_t operator()(Formula f) const { return f.hash(); }
};

/// Creates and owns formula nodes.
/// Thread safety: all methods may be called concurrently (one internal
/// mutex); nodes are immutable once made. Nodes live as long as the factory.
class FormulaFactory {
 public:
  FormulaFactory();
  ~FormulaFactory();
  FormulaFactory(const FormulaFactory&) = delete;
  FormulaFactory& operator=(const FormulaFactory&) = delete;

  Formula True();
  Formula False();
  Formula Constant(bool value) { return value ? True() : False(); }
  Formula Atom(std::string_view name);

  Formula Not(Formula f);
  Formula Next(Formula f);
  Formula WeakNext(Formula f);
  Formula Finally(Formula f);
  Formula Globally(Formula f);

  Formula And(std::vector<Formula> operands);
  Formula Or(std::vector<Formula> operands);
  Formula And(Formula a, Formula b) { return And(std::vector{a, b}); }
  Formula Or(Formula a, Formula b) { return Or(std::vector{a, b}); }
  Formula Xor(Formula a, Formula b);
  Formula Implies(Formula a, Formula b);
  Formula Equiv(Formula a, Formula b);
  Formula Until(Formula a, Formula b);
  Formula Release(Formula a, Formula b);
  Formula WeakUntil(Formula a, Formula b);
  Formula StrongRelease(Formula a, Formula b);

  /// Builds `op` over `operands` through the matching constructor above.
  Formula Make(Op op, std::vector<Formula> operands);

  /// Rebuilds `f` (possibly from another factory) inside this one.
  Formula Import(Formula f);

  /// Number of distinct nodes made so far.
  [[nodiscard]] std::size_t num_nodes() const;

 private:
  Formula Intern(Op op, std::string name, std::vector<Formula> children);
  Formula MakeNary(Op op, std::vector<Formula> operands);

  struct NodeHash {
    std::size_t operator()(const FormulaNode* n) const { return n->hash; }
  };
  struct NodeEq {
    bool operator()(const FormulaNode* a, const FormulaNode* b) const;
  };

  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<FormulaNode>> nodes_;
  std::unordered_set<const FormulaNode*, NodeHash, NodeEq> table_;
};

/// The atomic propositions of `f`, sorted by name, without duplicates.
std::vector<std::string> Propositions(Formula f);

/// The operands of a top-level `&`, or `{f}` itself.
std::vector<Formula> TopLevelConjuncts(Formula f);

/// Calls `visit` once per distinct node of `f` (children before parents).
void ForEachNode(Formula f, const std::function<void(Formula)>& visit);

/// True if `f` contains the atom `name`.
bool MentionsAtom(Formula f, std::string_view name);

}  // namespace selp::ltl

template <>
struct std::hash<selp::ltl::Formula> {
  std::size_t operator()(selp::ltl::Formula f) const { return f.hash(); }
};
