/// @file
/// A planning domain as one plug-in (docs/environments.md, "Domains as
/// plug-ins"): its name, how its environments are read and written, its
/// actions and rules, its execution-time model, and how tasks are generated
/// and phrased for it. Domains are registered by name; the planning core
/// (plan/) and the task generator only talk to this interface, so adding a
/// domain is one subclass and one RegisterDomain call. The simulator's side
/// of a domain (physics run and picture) is registered separately in sim/
/// (selp/sim/runner.h), because core/ never sees ODE.
///
/// Built in: "drone" (core/src/domain/drone.cc) and "tabletop"
/// (core/src/domain/tabletop.cc).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "selp/common/error.h"
#include "selp/common/json_request.h"
#include "selp/domain/environment.h"

namespace selp::domain {

/// The part of a plan's history that the domain's rules look at, packed by
/// the domain into 64 bits (0 before the first step).
using DomainState = std::uint64_t;

/// Collects the violations of an environment body while a domain reads its
/// entities, so that one error lists them all (with JSON Pointers).
class EnvReader {
 public:
  /// `root` is the environment's JSON Pointer in the request ("/env").
  explicit EnvReader(std::string root) : root_(std::move(root)) {}

  /// An array of three finite numbers (|x| <= 1e6; `positive`: > 0), or
  /// nullopt (absent, or a violation recorded).
  std::optional<Vec3> ReadVec3(const nlohmann::json* v,
                               const std::string& pointer,
                               bool positive = false);
  /// Records a bad or duplicate entity id (ids share one namespace).
  void CheckId(const std::optional<std::string>& id, const std::string& pointer,
               std::set<std::string>& seen);
  /// Takes over the violations of a nested ObjectReader::Finish().
  void Absorb(Result<void> r);
  void Fail(std::string pointer, std::string detail);
  [[nodiscard]] bool ok() const { return violations_.empty(); }
  /// env.invalid with every violation.
  [[nodiscard]] Error ToError() const;
  [[nodiscard]] const std::string& root() const { return root_; }

 private:
  std::string root_;
  std::vector<Violation> violations_;
};

/// The arguments of a generated constraint: `a`, `b` (goals) and `c`
/// (usually an item the task need not touch), as entity ids.
struct ConstraintArgs {
  std::string a, b, c;
};

/// One domain. Implementations are immutable; every method is const and
/// safe to call from many threads.
class Domain {
 public:
  virtual ~Domain() = default;

  /// The registry key and the environments' "domain" value ([a-z_]+).
  [[nodiscard]] virtual std::string_view name() const = 0;
  /// What one action is about, for messages: "room", "block".
  [[nodiscard]] virtual std::string_view action_noun() const = 0;
  /// Plural of action_noun(): "rooms", "blocks".
  [[nodiscard]] virtual std::string_view action_noun_plural() const = 0;
  [[nodiscard]] DomainKind kind() const { return DomainKind(name()); }

  // ---- Entities and actions -------------------------------------------
  /// Reads this domain's members of an environment object (everything but
  /// "domain", already read) into `env` (whose kind is set). Unknown
  /// members are reported by the caller's `top.Finish()`; record other
  /// problems in `reader`.
  virtual void Parse(ObjectReader& top, EnvReader& reader,
                     Environment& env) const = 0;
  /// Writes the entities in canonical form (all defaults explicit) into
  /// `out`, which already holds "domain".
  virtual void ToJson(const Environment& env, nlohmann::json& out) const = 0;
  /// The action ids in declaration order: the one-hot planning alphabet.
  [[nodiscard]] virtual std::vector<std::string> ActionIds(
      const Environment& env) const = 0;

  // ---- Rules (what plans may do, beyond the specification) ------------
  /// Most actions an environment may have (the state packing's limit).
  [[nodiscard]] virtual int max_actions() const { return 1 << 30; }
  /// The rules in words, for planning.unsatisfiable ("no room twice in a
  /// row").
  [[nodiscard]] virtual std::string_view rules_text() const = 0;
  /// The last action taken in `d`, or -1.
  [[nodiscard]] virtual int LastAction(DomainState d) const = 0;
  [[nodiscard]] virtual bool Feasible(DomainState d, int action) const = 0;
  [[nodiscard]] virtual DomainState Next(DomainState d, int action) const = 0;
  /// The part of `d` that constrains the future (liveness is memoised on
  /// it): states with equal keys have the same feasible continuations.
  [[nodiscard]] virtual DomainState FutureKey(DomainState d) const = 0;
  /// The actions that may still occur after `d`, as bits over actions
  /// 0..63 (actions from 64 on count as possible): a superset is always
  /// correct; the liveness search drops pairs whose specification cannot be
  /// met with these actions alone. Default: all (nothing is ruled out).
  [[nodiscard]] virtual std::uint64_t RemainingActions(DomainState) const {
    return ~std::uint64_t{0};
  }

  // ---- Execution-time model (domain/cost_model.h) ---------------------
  /// The (actions + 1) x actions matrix of estimated 48 Hz control steps,
  /// row-major; row 0 is from the start pose, row i + 1 after action i.
  [[nodiscard]] virtual std::vector<double> StepCosts(
      const Environment& env) const = 0;

  // ---- Task generation (plan/task_generator.h) ------------------------
  /// Separates this domain's layout seeds from other domains' (drone 1,
  /// tabletop 2; plug-ins: any other value below 256).
  [[nodiscard]] virtual std::uint64_t seed_tag() const = 0;
  /// A random layout drawn from `rng` (its kind set to this domain).
  [[nodiscard]] virtual Environment GenerateLayout(
      std::mt19937_64& rng) const = 0;
  /// A task's main goals: min_goals() + rng() % goal_choices() items.
  [[nodiscard]] virtual int min_goals() const = 0;
  [[nodiscard]] virtual int goal_choices() const = 0;
  /// The constraint pattern families tasks draw from (names known to the
  /// generator: ordered_visit, response, sequenced_visit,
  /// global_avoidance, future_avoidance, no_immediate, visit_once), in the
  /// order the generator's stream indexes them.
  [[nodiscard]] virtual const std::vector<std::string>& constraint_patterns()
      const = 0;

  // ---- Phrasings (the English of generated tasks) ---------------------
  [[nodiscard]] virtual int NumPhrasings(const std::string& pattern) const = 0;
  /// Phrasing number `variant` (modulo NumPhrasings) of a constraint.
  [[nodiscard]] virtual std::string PhraseConstraint(const std::string& pattern,
                                                     const ConstraintArgs& args,
                                                     int variant) const = 0;
  [[nodiscard]] virtual int NumMainPhrasings() const = 0;
  /// Phrasing number `variant` of the main task over `goals`.
  [[nodiscard]] virtual std::string PhraseMainTask(
      const std::vector<std::string>& goals, int variant) const = 0;
};

/// Adds `domain` to the registry (before it is used). Fails with
/// domain.duplicate when its name is taken, domain.invalid_name when it is
/// not [a-z_]+.
[[nodiscard]] Result<void> RegisterDomain(std::unique_ptr<const Domain> domain);

/// The registered domain called `name`, or null.
[[nodiscard]] const Domain* FindDomain(std::string_view name);

/// The registered domain called `name`, or env.unknown_domain (located at
/// `pointer`) naming the registered ones.
[[nodiscard]] Result<const Domain*> DomainNamed(
    std::string_view name, const std::string& pointer = "/env/domain");

/// The domain of `env`. An environment's kind is a registered domain
/// whenever it comes from ParseEnvironment or a domain's GenerateLayout;
/// @throws std::logic_error for one that is not (a programming error).
[[nodiscard]] const Domain& DomainOf(const Environment& env);
[[nodiscard]] const Domain& DomainOf(DomainKind kind);

/// The registered names, in registration order ("drone", "tabletop", ...).
[[nodiscard]] std::vector<std::string> DomainNames();
/// The names for messages: "\"drone\" or \"tabletop\"".
[[nodiscard]] std::string KnownDomains();

}  // namespace selp::domain
