// The compositional reader and the learned scorer: one test per failure
// class (routes, avoidance scope, general specifications, long commands)
// with sentences written for these tests, the property that every emitted
// formula parses and names only the command's atoms, and the scorer's
// training reproducibility.
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "selp/automata/equivalence.h"
#include "selp/ltl/formula.h"
#include "selp/ltl/parser.h"
#include "selp/ltl/trace_eval.h"
#include "selp/translate/embedded_translator.h"
#include "selp/translate/translator_scorer.h"

#include "support/equivalence.h"

namespace selp::translate {
namespace {

// The best reading of `text` over `atoms`.
std::string Top(std::string_view text, std::vector<std::string> atoms) {
  auto r = TranslateLifted(text, atoms);
  if (!r) return "error: " + r.error().reason;
  return r->front().formula;
}

// Whether some reading among the first `k` is equivalent to `want`.
bool InTop(std::string_view text, std::vector<std::string> atoms,
           const std::string& want, std::size_t k) {
  auto r = TranslateLifted(text, atoms);
  if (!r) return false;
  for (std::size_t i = 0; i < std::min(k, r->size()); ++i) {
    if (testing::EquivalentLtlf((*r)[i].formula, want)) return true;
  }
  return false;
}

void ExpectReads(std::string_view text, std::vector<std::string> atoms,
                 const std::string& want) {
  const std::string got = Top(text, atoms);
  EXPECT_TRUE(testing::EquivalentLtlf(got, want))
      << "'" << text << "' read as " << got << ", want " << want;
}

const std::vector<std::string> kAB = {"a", "b"};
const std::vector<std::string> kABC = {"a", "b", "c"};
const std::vector<std::string> kBC = {"b", "c"};
const std::vector<std::string> kAC = {"a", "c"};
const std::vector<std::string> kABCD = {"a", "b", "c", "d"};

TEST(ReaderTest, RoutesAreSequences) {
  ExpectReads("drive through a to b", kAB, "F (a & F b)");
  ExpectReads("head to b via a", kAB, "F (a & F b)");
  ExpectReads("make your way to b by way of a", kAB, "F (a & F b)");
  ExpectReads("walk past a to b", kAB, "F (a & F b)");
  ExpectReads("fly from a to b", kAB, "F (a & F b)");
  ExpectReads("get to b by first visiting a", kAB, "F (a & F b)");
  ExpectReads("keep going until you reach b", {"b"}, "F b");
  ExpectReads("go past a and b to c", kABC, "F (a & F (b & F c))");
  // "take a to b": the way in text order, as a route.
  ExpectReads("take a to b", kAB, "F (a & F b)");
  ExpectReads("go to c and take a to b", kABC, "F (c & F (a & F b))");
}

TEST(ReaderTest, EmphaticAlwaysAndRoutesByVisiting) {
  // An opening "always" on a route or sequence of places repeats nothing.
  ExpectReads("always go through a to get to b", kAB, "F (a & F b)");
  ExpectReads("always go from a to b", kAB, "F (a & F b)");
  ExpectReads("always go through a before going to b", kAB, "F (a & F b)");
  // On places without an order it still patrols.
  ExpectReads("always go to a and b", kAB, "G F a & G F b");
  // "once there" is the conjunction, not the count "once".
  ExpectReads("go to b. once there, you may go to a", kAB, "F b");
  // "by touching a", "by visiting a": a route through a.
  ExpectReads("go to b by touching a", kAB, "F (a & F b)");
  ExpectReads("go to b by visiting a", kAB, "F (a & F b)");
}

TEST(ReaderTest, AvoidanceScope) {
  // Restricted: avoided on the way to the goal (the datasets' reading of
  // "to a but not through b" and "do not visit b without visiting a").
  ExpectReads("go to a without touching b", kAB, "!b U a");
  ExpectReads("avoid b until you reach a", kAB, "!b U a");
  ExpectReads("never enter b before a", kAB, "!b U a");
  // "always" makes the avoidance global.
  ExpectReads("navigate to a, always avoiding b", kAB, "F a & G !b");
  ExpectReads("navigate to a always avoiding b", kAB, "F a & G !b");
  ExpectReads("do not leave a", {"a"}, "G a");
  ExpectReads("you must never leave a", {"a"}, "G a");
  // A leave with no object after a visit keeps the place for good.
  ExpectReads("move to a and dont ever leave", {"a"}, "F G a");
  // The other scope stays an alternative reading.
  EXPECT_TRUE(InTop("go to a without touching b", kAB, "F a & G !b", 4));
  // An avoided way to a goal forbids the way; "but never through b"
  // forbids b.
  ExpectReads("always avoid going to a through b", kAB, "!b U a");
  ExpectReads("never go through b to a", kAB, "!b U a");
  ExpectReads("never pass through a or b", kAB, "G !a & G !b");
  ExpectReads("go to a but never through b", kAB, "F a & G !b");
  // "on your way to a", "without first", a later verb of motion.
  ExpectReads("avoid b on your way to a", kAB, "!b U a");
  ExpectReads("stay away from b en route to a", kAB, "!b U a");
  ExpectReads("go to a without first passing through b", kAB, "!b U a");
  ExpectReads("go to a but do not first go through b", kAB, "!b U a");
  ExpectReads("avoid b and travel to a", kAB, "F a & G !b");
  ExpectReads("visit b on your way to a", kAB, "F (b & F a)");
  // A place avoided and permitted once the goal is reached is avoided
  // until then; permitted, it is no goal.
  ExpectReads("avoid b on your way to a. once you get to a you can go to b",
              kAB, "!b U a");
  EXPECT_TRUE(InTop(
      "go to a while avoiding b and if you have reached a then you can go "
      "to b",
      kAB, "!b U a", 2));
  ExpectReads("avoid b and go to a. if you reached a then you can go to b", kAB,
              "!b U a");
}

TEST(ReaderTest, GeneralSpecificationEnglish) {
  const std::vector<std::string> rq = {"request", "grant"};
  ExpectReads("every request is eventually followed by grant", rq,
              "G (request -> F grant)");
  ExpectReads("each a is answered by b sooner or later", kAB, "G (a -> F b)");
  ExpectReads("p and q are never true together", {"p", "q"}, "G !(p & q)");
  ExpectReads("whenever a happens, b must hold right after", kAB,
              "G (a -> X b)");
  ExpectReads("keep a until b", kAB, "a U b");
  ExpectReads("a holds until b holds", kAB, "a U b");
  ExpectReads("a happens infinitely often", {"a"}, "G F a");
  // (Steps where a happens, as the experts' collections count them.)
  ExpectReads("a happens at most once", {"a"}, "!F (a & X F a)");
  ExpectReads("visit a at most once", {"a"},
              "!F (a & (a U (!a & (!a U F a))))");
  ExpectReads("if a holds then eventually b, otherwise c must hold", kABC,
              "G ((a -> F b) & (!a -> c))");
  ExpectReads("if a holds then if b holds then c must hold", kABC,
              "a -> (b -> c)");
  ExpectReads("b is always true", {"b"}, "G b");
}

TEST(ReaderTest, LongCommands) {
  ExpectReads("go to a, then b, then c and finally d", kABCD,
              "F (a & F (b & F (c & F d)))");
  ExpectReads("visit a and then b, after that head to c", kABC,
              "F (a & F (b & F c))");
  ExpectReads("once you reach a, go to b, then c", kABC, "F (a & F (b & F c))");
  // A choice of places is one step of the sequence.
  ExpectReads("go to a or b, then c", kABC, "F ((a | b) & F c)");
  ExpectReads("go to a then b then c but never d", kABCD,
              "F (a & F (b & F c)) & G !d");
  ExpectReads("before going to c, visit a and then b", kABC,
              "F (a & F (b & F c))");
  // Known limit: here the scorer still ranks the grammar's readings
  // first; the reader's reading is among the first four.
  EXPECT_TRUE(InTop("visit a, avoid d until you reach b, then go to c", kABCD,
                    "F (a & (!d U (b & F c)))", 4));
}

// Property English: temporal adverbs, weak until, release, bounded next,
// precedence, persistence, counting of states, "one of", negation scope.
// Sentences written for these tests (not rows of tests/data/nl2ltl).
TEST(ReaderTest, SpecificationOperators) {
  ExpectReads("a remains true unless b", kAB, "a W b");
  ExpectReads("c releases a", {"c", "a"}, "c R a");
  ExpectReads("a must hold up to and including the point where b holds", kAB,
              "b R a");
  ExpectReads("whenever a occurs, b holds within three steps", kAB,
              "G (a -> (X b | X X b | X X X b))");
  ExpectReads("if a is true, then b is true two steps later", kAB,
              "a -> X X b");
  ExpectReads("from some point on, b is always true", {"b"}, "F G b");
  EXPECT_TRUE(InTop("b is true at most once", {"b"}, "!F (b & X F b)", 4));
  ExpectReads("at least one of a, b or c holds at every step", kABC,
              "G (a | b | c)");
  ExpectReads("at most one of a, b and c is true at any time", kABC,
              "G (!(a & b) & !(a & c) & !(b & c))");
  ExpectReads("a is not always true", {"a"}, "F !a");
  ExpectReads("b happens right after every a", kAB, "G (a -> X b)");
  ExpectReads("if b occurs, then a has occurred before", kAB, "!b W a");
  EXPECT_TRUE(InTop("b may occur only after a has occurred", kAB, "!b W a", 4));
  ExpectReads("whenever a is true, b is true until c is true", kABC,
              "G (a -> (b U c))");
  ExpectReads("as soon as a holds, b holds from then on", kAB, "G (a -> G b)");
  ExpectReads("a never holds and b always holds", kAB, "G !a & G b");
  ExpectReads("whenever a, c must hold in the next state and b eventually",
              kABC, "G (a -> (X c & F b))");
  ExpectReads("in the following step a holds", {"a"}, "X a");
  ExpectReads(
      "whenever a holds, b holds next; and whenever b holds, c holds next",
      kABC, "G (a -> X b) & G (b -> X c)");
  // A bare adverb scopes the whole command. Known limit: here and below
  // (InTop) the reader's reading is proposed but the shipped scorer ranks
  // a grammar reading first.
  EXPECT_TRUE(
      InTop("at every step, if a holds then b holds", kAB, "G (a -> b)", 4));
}

// Connectives between whole properties: "or" between clauses, an
// implication whose condition is itself temporal (not re-globalised),
// equality of two propositions, a clause that starts at the next step, and
// "never again". Sentences written for this test.
TEST(ReaderTest, PropertiesJoinedAsWholes) {
  ExpectReads("either b holds at every step or a holds right after", kAB,
              "G b | X a");
  ExpectReads("a holds until b holds, or a holds forever", kAB,
              "(a U b) | G a");
  ExpectReads("go to a or go to b", kAB, "F a | F b");
  // A permission covers both alternatives and obliges nothing.
  ExpectReads("go to a, then you may go to b or stay at a", kAB, "F a");
  // A list is still one clause.
  ExpectReads("eventually a or b holds", kAB, "F (a | b)");
  ExpectReads(
      "if b is true infinitely often, then a is true infinitely "
      "often as well",
      kAB, "G F b -> G F a");
  ExpectReads("if a always holds, then b eventually holds", kAB, "G a -> F b");
  // A bare "if" between statements speaks of the first step; "ever",
  // "whenever", an "always" of the rule, a necessary condition, the
  // response pattern or an instruction make it a standing rule.
  ExpectReads("if a holds then b holds", kAB, "a -> b");
  ExpectReads("if a ever holds then b holds", kAB, "G (a -> b)");
  ExpectReads("a always holds if b holds", kAB, "G (b -> a)");
  ExpectReads("a cannot hold unless b holds", kAB, "G (a -> b)");
  ExpectReads("a holds only if b holds", kAB, "G (a -> b)");
  // (Its states joined by "and"; a visit's necessary state is checked at
  // every step, a visit's necessary visit orders them.)
  ExpectReads("a holds only if b is true and c is false", kABC,
              "G (a -> (b & !c))");
  ExpectReads("a holds if b is true and c is true", kABC, "(b & c) -> a");
  ExpectReads("only go into a when b is true", kAB, "G (a -> b)");
  ExpectReads("a may only be true while b is true", kAB, "G (a -> b)");
  ExpectReads("visit a and visit b only if a is visited", kAB,
              "F a & (!b U (a & F b))");
  ExpectReads("if a holds then eventually b holds", kAB, "G (a -> F b)");
  ExpectReads("if a holds, b holds at some later step", kAB, "G (a -> X F b)");
  ExpectReads("if you reach a then go to b", kAB, "G (a -> F b)");
  // So is "if and only if"; "exactly when" and a relation to the previous
  // step are rules for every step.
  ExpectReads("a holds if and only if b holds in the next step", kAB,
              "a <-> X b");
  ExpectReads("a is true exactly when b is false", kAB, "G (a <-> !b)");
  ExpectReads("a holds if and only if b held in the previous step", kAB,
              "G (X a <-> b)");
  ExpectReads("whenever c holds, a and b are the same", kABC,
              "G (c -> (a <-> b))");
  ExpectReads("a is always equal to b", kAB, "G (a <-> b)");
  ExpectReads("whenever a occurs, b holds from the next step on", kAB,
              "G (a -> X G b)");
  ExpectReads("whenever a occurs, b eventually holds from the next step on",
              kAB, "G (a -> X F b)");
  ExpectReads("once b has happened, a never happens again", kAB,
              "G (b -> X G !a)");
  ExpectReads("b and a are never true at the same time", kAB, "G !(a & b)");
  ExpectReads("sooner or later a and b hold together", kAB, "F (a & b)");
  // Logic's vocabulary: "implies" is one implication; an opening "always"
  // or "it is always the case that" puts the command under G.
  ExpectReads("b implies a", kAB, "b -> a");
  ExpectReads("it is always true that a implies b", kAB, "G (a -> b)");
  ExpectReads("always, b implies that a eventually holds", kAB, "G (b -> F a)");
}

TEST(ReaderTest, NegatedPropositionsFramesAndCountedSteps) {
  // A negated proposition is a literal, not the clause's avoidance.
  ExpectReads("at some point b is false", kAB, "F !b");
  ExpectReads("a stays true until b is not true", kAB, "a U !b");
  ExpectReads("whenever a does not hold, b holds", kAB, "G (!a -> b)");
  ExpectReads("it always holds that c is low", kABC, "G !c");
  ExpectReads("b is never false", kAB, "G b");
  // A pair denied together; alternatives each negated.
  ExpectReads("whenever a and b are not true, c holds in the next step", kABC,
              "G (!(a & b) -> X c)");
  ExpectReads("at every step, a or c is false", kABC, "G (!a | !c)");
  // A property's plain state holds where it starts.
  ExpectReads("a is true and c is false", kABC, "a & !c");
  // Stacked frames, and a frame after a connective scoping its clause.
  ExpectReads("it eventually holds that b is true forever", kAB, "F G b");
  ExpectReads("it is not the case that a always holds", kAB, "!G a");
  ExpectReads("it eventually holds that if b holds then a holds thereafter",
              kAB, "F (b -> G a)");
  ExpectReads(
      "it eventually holds that a holds, and it always holds that b is "
      "false",
      kAB, "F a & G !b");
  // Counted steps.
  ExpectReads("whenever b holds, a holds in the state after the next state",
              kAB, "G (b -> X X a)");
  ExpectReads("c holds after two or more steps", kABC, "X X F c");
  ExpectReads("whenever a holds, b holds in the next three steps", kAB,
              "G (a -> (b | X b | X X b))");
  ExpectReads("if in the next step a is true, then b is true", kAB, "X a -> b");
  ExpectReads("b never holds two steps in a row", {"b", "c"}, "G !(b & X b)");
  ExpectReads("the value of a flips at every step", kAB,
              "G ((a -> X !a) & (!a -> X a))");
  // Counting a state, the subject "it", and a delayed until.
  ExpectReads("c holds in exactly one step", kABC, "F c & G (c -> X G !c)");
  ExpectReads("each time a holds, it is false at the next step", kAB,
              "G (a -> X !a)");
  ExpectReads("whenever b holds, it can not hold again until a holds", kAB,
              "G (b -> X (!b U a))");
  // A second predicate of the one subject.
  ExpectReads("b starts out true and is false at the next step", kAB,
              "b & X !b");
  // A fronted time phrase scopes what follows it.
  ExpectReads("whenever c holds, in the next step a holds until b holds", kABC,
              "G (c -> X (a U b))");
  ExpectReads("in the next state, b holds or c is false", kABC, "X (b | !c)");
  // A necessary condition, and an until waiting for two states.
  ExpectReads("c holds only when a holds", kABC, "G (c -> a)");
  ExpectReads("a holds until b is false and c is true", kABC, "a U (!b & c)");
}

// Missions as people write them: marked steps that come first, an
// avoidance on the way, purpose clauses, polite requests.
TEST(ReaderTest, OnTheWayBeforeThatAndRequests) {
  ExpectReads("head to b, and stop at a on the way", kAB, "F (a & F b)");
  ExpectReads("go to c, but see a before that", kABC, "F (a & F c)");
  ExpectReads("get to b. never touch c on your way", kABC, "!c U b");
  ExpectReads("remain on a in order to reach b", kAB, "F b & G a");
  ExpectReads("drive to c while staying out of a", kABC, "F c & G !a");
  ExpectReads("walk into b and never leave it", kAB, "F G b");
  ExpectReads("would you go to c, then a, then b", kABC, "F (c & F (a & F b))");
  ExpectReads("see b, a and c one after another", kABC, "F (b & F (a & F c))");
  ExpectReads("walk to c and keep clear of a until you get there", kABC,
              "F c & (!a U c)");
  ExpectReads("pass through b to reach a", kAB, "F (b & F a)");
  ExpectReads("grab a coffee at c on your way to b", {"b", "c"}, "F (c & F b)");
  ExpectReads("go to b, and when you are done there, go to c", kABC,
              "F (b & F c)");
  ExpectReads("travel to a but stay off c", kABC, "F a & G !c");
  ExpectReads("fly over to c, passing by b", kABC, "F (b & F c)");
}

// A visit at every time is a repetition; "at least once" counts nothing.
TEST(ReaderTest, AtAnyTimeEventuallyRepeats) {
  ExpectReads("at any point in time, you should visit a at some later point",
              kAB, "G F a");
  ExpectReads("go to b at least once", kAB, "F b");
}

// The scopes of the property specification patterns, with their
// published LTL mappings, and the relation verbs.
TEST(ReaderTest, SpecificationPatternScopes) {
  ExpectReads("between b and c, a is never true", kABC,
              "G ((b & !c & F c) -> (!a U c))");
  ExpectReads("after b, a is true at every step", kAB, "G (b -> G a)");
  ExpectReads("before c holds, a becomes true at some point", {"a", "c"},
              "!c W (a & !c)");
  ExpectReads("a eventually holds after b until c", kABC,
              "G ((b & !c) -> (!c U (a & !c)))");
  ExpectReads("between a and b, d responds to c", kABCD,
              "G ((a & !b & F b) -> ((c -> (!b U (d & !b))) U b))");
  ExpectReads("b precedes a", kAB, "!a W b");
  ExpectReads("a is always preceded by b", kAB, "!a W b");
  ExpectReads("c responds to a", {"a", "c"}, "G (a -> F c)");
  ExpectReads("c always follows a", {"a", "c"}, "G (a -> F c)");
  // A mission keeps its steps.
  ExpectReads("after visiting a, go to b", kAB, "F (a & F b)");
}

// The scoped readings on traces: the property binds inside its scope
// only (an independent check of the mappings, by direct evaluation).
TEST(ReaderTest, ScopedPropertiesBindInsideTheirScope) {
  ltl::FormulaFactory factory;
  auto holds = [&](std::string_view text, std::vector<std::string> atoms,
                   const ltl::NamedTrace& prefix,
                   const ltl::NamedTrace& cycle) {
    auto f = ltl::ParseFormula(factory, Top(text, atoms));
    EXPECT_TRUE(f.has_value()) << text;
    return f && ltl::HoldsLtlOnLasso(*f, prefix, cycle);
  };
  const std::string between = "between b and c, a is never true";
  EXPECT_FALSE(holds(between, kABC, {{"b"}, {"a"}, {"c"}}, {{}}));
  EXPECT_TRUE(holds(between, kABC, {{"a"}, {"b"}, {"c"}, {"a"}}, {{}}));
  // The scope is not closed: nothing is owed.
  EXPECT_TRUE(holds(between, kABC, {{"b"}, {"a"}}, {{}}));
  const std::string after = "after b, a is true at every step";
  EXPECT_TRUE(holds(after, kAB, {{}, {}}, {{"a"}}));
  EXPECT_FALSE(holds(after, kAB, {{"b", "a"}, {}}, {{"a"}}));
  const std::string until = "a eventually holds after b until c";
  EXPECT_TRUE(holds(until, kABC, {{"b"}, {"a"}, {"c"}}, {{}}));
  EXPECT_FALSE(holds(until, kABC, {{"b"}, {"c"}, {"a"}}, {{}}));
  EXPECT_FALSE(holds(until, kABC, {{"b"}}, {{}}));  // c never comes
}

TEST(ReaderTest, ConditionsOfStatesAndOrdinalSteps) {
  ExpectReads("a holds exactly when b holds", kAB, "G (a <-> b)");
  ExpectReads("as long as a holds, b holds", kAB, "G (a -> b)");
  ExpectReads("in every state where a is false, b is true", kAB, "G (!a -> b)");
  ExpectReads("a is true in the third state", {"a"}, "X X a");
  ExpectReads("b holds only finitely often", {"b"}, "F G !b");
  ExpectReads("b never holds twice in a row", {"b"}, "G !(b & X b)");
  ExpectReads("it is impossible for a and b to be true at the same time", kAB,
              "G !(a & b)");
  // A condition of clauses joined by "or" or "until" before its "then".
  ExpectReads("if a holds or b holds then c holds", kABC, "(a | b) -> c");
  ExpectReads("if a is false until b is true, then c is true", kABC,
              "(!a U b) -> c");
  ExpectReads("if a holds, b holds or c holds", kABC, "a -> (b | c)");
  // A condition without its consequent is no reading of its first clause.
  EXPECT_FALSE(TranslateLifted("if a holds or b holds", kAB).has_value());
}

// Commas and qualifiers of template-like commands with names.
TEST(ReaderTest, CommasAfterSubjectsAndClosingClauses) {
  ExpectReads("b, c, and d, should never be visited", {"b", "c", "d"},
              "G !b & G !c & G !d");
  ExpectReads("make sure b, is reached infinitely often", {"b"}, "G F b");
  ExpectReads("fly to c, b, and d, repeatedly", {"b", "c", "d"},
              "G F b & G F c & G F d");
  ExpectReads("go to c, after going to b", {"b", "c"}, "F (b & F c)");
  ExpectReads("visit all three places b, c, and d", {"b", "c", "d"},
              "F b & F c & F d");
  ExpectReads("fly directly to c", {"c"}, "F c");
  ExpectReads("drive to c, going through b", {"b", "c"}, "F (b & F c)");
}

TEST(ReaderTest, PersistenceTurnsOneOffsAndExistenceBefore) {
  ExpectReads("c is true from some point on", {"c"}, "F G c");
  ExpectReads("b and c hold in turn", {"b", "c"},
              "G ((b -> X c) & (c -> X b))");
  ExpectReads("there is no state where b holds and c does not", {"b", "c"},
              "G !(b & !c)");
  ExpectReads("if c holds now, then b holds in the next step", {"b", "c"},
              "c -> X b");
  ExpectReads("eventually b holds and from then on b never stops holding",
              {"b"}, "F G b");
  ExpectReads("c is true precisely in the states where b is true", {"b", "c"},
              "G (c <-> b)");
  ExpectReads("c holds at least once before b holds", {"b", "c"},
              "!b W (c & !b)");
  ExpectReads("b holds infinitely often, and c is true only finitely often",
              {"b", "c"}, "G F b & F G !c");
  ExpectReads("b holds in each of the next three steps", {"b"},
              "X b & X X b & X X X b");
  // A scope's body of no pattern's shape is read whole.
  ExpectReads("after b becomes true, c is true in the following step",
              {"b", "c"}, "G (b -> X c)");
  // A mission's "before" is a sequence.
  ExpectReads("visit c before going to b", {"b", "c"}, "F (c & F b)");
}

TEST(ReaderTest, ElidedPredicatesAndStatedConditions) {
  // Placeholders alone beside a stated property share its predicate.
  ExpectReads("a is true if and only if b or c", kABC, "a <-> (b | c)");
  ExpectReads("a holds only if b does", kAB, "G (a -> b)");
  ExpectReads("if a is true then b", kAB, "a -> b");
  ExpectReads("whenever a holds, b and c", kABC, "G (a -> (b & c))");
  // A mission's goal stays a goal.
  ExpectReads("if you see a, then b", kAB, "G (a -> F b)");
  // Conditions stated as "given that", "provided that", "on condition
  // that".
  ExpectReads("a is true given that b is true", kAB, "b -> a");
  ExpectReads("given that a holds, b holds in the next step", kAB, "a -> X b");
  ExpectReads("a holds on condition that b holds", kAB, "b -> a");
  ExpectReads("assuming that a holds, b holds", kAB, "a -> b");
}

TEST(ReaderTest, ValuesOverStepsFramesAndAdverbs) {
  // A second value of the same subject, counted from the clause before.
  ExpectReads(
      "whenever a is on, it is off in the next state and on again in the "
      "state after that",
      kAB, "G (a -> (X !a & X X a))");
  ExpectReads("a is off now and on in the next state", kAB, "!a & X a");
  // "in the same state" is at once.
  ExpectReads("a and b cannot hold in the same state", kAB, "G !(a & b)");
  // "always" over the condition's steps.
  ExpectReads("a is always true when b is true", kAB, "G (b -> a)");
  ExpectReads("a always holds if b holds", kAB, "G (b -> a)");
  ExpectReads("if b holds, a always holds from then on", kAB, "b -> G a");
  // "always eventually" is infinitely often; "eventually always" is a
  // persistence.
  ExpectReads("b is always eventually true", kAB, "G F b");
  ExpectReads("a and b are always eventually true", kAB, "G F a & G F b");
  ExpectReads("b is eventually always true", kAB, "F G b");
  // A condition stated without its verb.
  ExpectReads("if a infinitely often then b infinitely often", kAB,
              "G F a -> G F b");
  // "from any state": every state.
  ExpectReads("from any state, eventually a holds", kAB, "G F a");
  // "also" after a verb is an adverb, not a new clause.
  ExpectReads("if a is initially on, then it is also on after three steps", kAB,
              "a -> X X X a");
}

TEST(ReaderTest, LaterStepsDeadlinesAndStopping) {
  // A later step after a stated one, the time phrase the sequence's.
  ExpectReads("a holds and at some time after that b holds", kAB, "a & F b");
  ExpectReads(
      "in the next moment, a holds and at some time after that b "
      "holds",
      kAB, "X (a & F b)");
  ExpectReads(
      "a is true in the next step and eventually after that b is "
      "true",
      kAB, "X (a & F b)");
  // "but not both": exactly one; "until then": until the clause before.
  ExpectReads("either a holds or b holds, but not both", kAB,
              "(a | b) & !(a & b)");
  ExpectReads("at every step, either a holds or b holds, but not both", kAB,
              "G ((a | b) & !(a & b))");
  ExpectReads("a eventually holds and b holds until then", kAB, "b U a");
  ExpectReads("whenever a holds, b holds at the same time or in the next step",
              kAB, "G (a -> (b | X b))");
  // A deadline: now or in the next step.
  ExpectReads("whenever a holds, b holds by the next step at the latest", kAB,
              "G (a -> (b | X b))");
  // What stops is the subject; "stop at" a place is a visit.
  ExpectReads("a eventually stops", kAB, "F G !a");
  ExpectReads("eventually a stops holding", kAB, "F G !a");
  ExpectReads("a never stops", kAB, "G a");
  ExpectReads("never stop at a", kAB, "G !a");
  ExpectReads("go to b but never stop at a", kAB, "F b & G !a");
}

TEST(ReaderTest, WeakUntilAndAvoidanceFromAStepOn) {
  // What must hold is the subject of "hold" ("never let any of a, or b,
  // hold" still forbids both).
  ExpectReads("p must hold until q does, and q must hold eventually",
              {"p", "q"}, "p U q");
  ExpectReads("never let any of a, or b, hold", kAB, "G !a & G !b");
  // An until whose end need not come is weak.
  ExpectReads("a must hold until b holds, but b need not ever hold", kAB,
              "a W b");
  ExpectReads("a holds until b, though b may never hold", kAB, "a W b");
  ExpectReads("a remains false until b holds, and b need not ever hold", kAB,
              "!a W b");
  ExpectReads("a holds until b holds, and b might never hold", kAB, "a W b");
  ExpectReads("a holds until b holds, even if b never holds", kAB, "a W b");
  ExpectReads("a may occur only after b, and b is not required to ever happen",
              kAB, "!a W b");
  // Talk before a condition; "ever" under a denying frame; "its" for "it's".
  ExpectReads("so basically if a is true then b is true", kAB, "a -> b");
  ExpectReads("it is not the case that a and b are ever true together", kAB,
              "!F (a & b)");
  ExpectReads("its not true that a holds infinitely often", {"a"}, "!G F a");
  ExpectReads("fly to a, then land on b and stay there", kAB, "F (a & F G b)");
  // "including that one" keeps the step; "if it isn't," is the else
  // branch (after its comma too); "and just stay there".
  ExpectReads(
      "once a has occurred, b holds at every subsequent step, "
      "including that one",
      kAB, "G (a -> G b)");
  ExpectReads("if a is true, go to b; if it isn't, go to c", kABC,
              "(a -> F b) & (!a -> F c)");
  ExpectReads("if a is true, go to b, otherwise, go to c", kABC,
              "(a -> F b) & (!a -> F c)");
  ExpectReads("go to a and just stay there", {"a"}, "F G a");
  // A response counted in steps after its cause; "followed by b exactly
  // two steps later" is no "within".
  ExpectReads("a holds exactly two steps after each b", kAB, "G (b -> X X a)");
  ExpectReads("every a is followed by b exactly two steps later", kAB,
              "G (a -> X X b)");
  // "each of" lists; "in the next cycle" is a step, not a repetition; a
  // precedence's end need not come after "before" too.
  ExpectReads("each of a and b is true infinitely often", kAB, "G F a & G F b");
  ExpectReads("whenever b holds, a holds in the next cycle", kAB,
              "G (b -> X a)");
  ExpectReads("a is never true before b holds, and b need not ever hold", kAB,
              "!a W b");
  // A request to write the property down says nothing; a remark that a
  // precedence's end need not come, in a sentence of its own, is the
  // precedence's.
  ExpectReads("how do i write in ltl that a always holds", {"a"}, "G a");
  ExpectReads("i need to express that a is eventually true", {"a"}, "F a");
  ExpectReads(
      "a never becomes true before b has been true. note that b might never "
      "happen at all",
      kAB, "!a W b");
  // Robot English: a motion kept up, "either order", "doesn't matter
  // which first", "steering clear of".
  ExpectReads("keep swinging by a every so often", {"a"}, "G F a");
  EXPECT_TRUE(InTop("visit a and b in either order while steering clear of c",
                    kABC, "F a & F b & G !c", 1));
  ExpectReads("go to a b and c doesnt matter which first", kABC,
              "F a & F b & F c");
  // A condition on where the system starts is one of the first step.
  ExpectReads("if the system starts in a, b eventually holds", kAB, "a -> F b");
  ExpectReads("if the elevator starts on a, it eventually reaches b", kAB,
              "a -> F b");
  // Remarks on what the property says already.
  ExpectReads(
      "whenever a holds, b holds within the next two steps, not "
      "counting the step in which a holds",
      kAB, "G (a -> (X b | X X b))");
  ExpectReads(
      "a stays true until b holds, b is not required to ever hold, "
      "in which case a stays true forever",
      kAB, "a W b");
  // "a forever" states a value; a release holds a state, not its G; a
  // request to check; self-corrections without commas; "->" implies.
  ExpectReads("a forever. never b.", kAB, "G a & G !b");
  ExpectReads("a stays true up to and including the moment b holds", kAB,
              "b R a");
  ExpectReads("check that a is eventually true and that b is never true", kAB,
              "F a & G !b");
  ExpectReads(
      "the property is saying a must hold in all the states after b "
      "becomes true",
      kAB, "G (b -> G a)");
  ExpectReads("go to a no wait go to b first and then a", kAB, "F (b & F a)");
  ExpectReads("fly to a, actually scratch that, go to b instead", kAB, "F b");
  // An eventual clause strictly after a step is one step after another;
  // an eventual one "only after" a precedence that still comes.
  ExpectReads("b holds at some step strictly after a step where a holds", kAB,
              "F (a & X F b)");
  ExpectReads("b eventually holds, but only after a holds", kAB,
              "F b & (!b W a)");
  // The step where an until's goal holds is the goal's; "from any moment
  // at which" is a standing condition, after "and" too.
  ExpectReads(
      "a holds until b holds, and at the step where b holds, c holds "
      "too",
      kABC, "a U (b & c)");
  ExpectReads(
      "a holds unless b occurs, and from any moment at which b "
      "occurs, a is false forever",
      kAB, "(a W b) & G (b -> G !a)");
  ExpectReads("at any time, a holds", {"a"}, "G a");
  // A deadline's "no later than"; "the very next step"; "never leaves a"
  // keeps a from that step on.
  ExpectReads("whenever a holds, b holds no later than the next step", kAB,
              "G (a -> (b | X b))");
  ExpectReads("from the very next step onward, a holds forever", {"a"},
              "X G a");
  ExpectReads("once the system enters a, it never leaves a", {"a"},
              "G (a -> G a)");
  // "in that same step or in one of the next two steps"; "stay off".
  ExpectReads(
      "whenever a holds, b holds in that same step or in one of the "
      "next two steps",
      kAB, "G (a -> (b | X b | X X b))");
  ExpectReads("stay off a until you have reached b", kAB, "!a U b");
  // A remark that an until's end comes says what the until says.
  ExpectReads(
      "every time a happens, b must hold until c occurs, and c must "
      "occur",
      kABC, "G (a -> (b U c))");
  ExpectReads("a holds until b holds, which it must", kAB, "a U b");
  // A closing "at a step where" is a standing condition.
  ExpectReads("b is never true at a step where a is false", kAB,
              "G (!a -> !b)");
  // A restated statement is read as its restatement.
  ExpectReads(
      "a is never immediately followed by b; that is, whenever a holds, b "
      "is false in the next state",
      kAB, "G (a -> X !b)");
  ExpectReads("a is rarely true, i. e. a holds only finitely often. b holds",
              kAB, "F G !a & b");
  // An until that starts at some step.
  ExpectReads("eventually a is false until b holds", kAB, "F (!a U b)");
  ExpectReads("if c holds, then at some point a holds until b holds", kABC,
              "c -> F (a U b)");
  // "after that", "afterwards": avoided from the step on.
  ExpectReads("a must eventually hold, and after that b must never hold", kAB,
              "F (a & G !b)");
  EXPECT_TRUE(
      InTop("go to a and after that never go to b", kAB, "F (a & G !b)", 3));
  ExpectReads("visit a, and afterwards avoid b", kAB, "F (a & X G !b)");
  // "proceed to b" is a move ("b does not proceed a" misspells precede).
  ExpectReads("go to a, then proceed to b", kAB, "F (a & F b)");
  // "before it": the one named before it comes first.
  ExpectReads("there is no b without an a before it", kAB, "!b U a");
}

TEST(ReaderTest, RelationWordsAndWholeTraceQualifiers) {
  ExpectReads("c leads to b", {"b", "c"}, "G (c -> F b)");
  ExpectReads("b always leads to c eventually", {"b", "c"}, "G (b -> F c)");
  ExpectReads("c causes b in the next step", {"b", "c"}, "G (c -> X b)");
  ExpectReads("b is necessary for c", {"b", "c"}, "G (c -> b)");
  ExpectReads("c is sufficient for b", {"b", "c"}, "G (c -> b)");
  ExpectReads("b and c are mutually exclusive", {"b", "c"}, "G !(b & c)");
  ExpectReads("c is true in some state", {"c"}, "F c");
  ExpectReads("in all states, b or c holds", {"b", "c"}, "G (b | c)");
  ExpectReads("b holds in every state after the first one", {"b"}, "X G b");
  ExpectReads("if b is ever true, c becomes true afterwards", {"b", "c"},
              "G (b -> F c)");
}

TEST(ReaderTest, StrictlyLaterAndOnlyAfter) {
  ExpectReads("c becomes true strictly after b becomes true", {"b", "c"},
              "!c W (b & !c)");
  ExpectReads("c can only occur after b has occurred", {"b", "c"}, "!c W b");
  ExpectReads("b is true at some point and c is true at some later point",
              {"b", "c"}, "F (b & X F c)");
  // A mission's "later" is its next step.
  ExpectReads("visit b and later c", {"b", "c"}, "F (b & F c)");
}

TEST(ReaderTest, WaitingThereAndAvoidanceForGood) {
  ExpectReads("fly to b and wait there until c happens", {"b", "c"},
              "F (b & (b U c))");
  ExpectReads("go to b without ever stopping at c or d", {"b", "c", "d"},
              "F b & G !c & G !d");
  ExpectReads("reach b, then avoid c for the rest of the time", {"b", "c"},
              "F (b & G !c)");
  ExpectReads("go back and forth between b and c", {"b", "c"}, "G F b & G F c");
  // A plain "stay there" keeps the place for good.
  ExpectReads("fly to b and stay there", {"b"}, "F G b");
}

TEST(ReaderTest, LeavingAPlaceAndPronounObjects) {
  ExpectReads("go into b, leave it, and go into it again", {"b"},
              "F (b & F (!b & F b))");
  ExpectReads("enter b, exit it, then fly to c", {"b", "c"},
              "F (b & F (!b & F c))");
  // "never leave it" keeps the place.
  ExpectReads("go to b and never leave it", {"b"}, "F G b");
}

TEST(ReaderTest, SimultaneousAndShiftedConditions) {
  ExpectReads("b is never true while a is true", kAB, "G (a -> !b)");
  ExpectReads("c holds at least until a holds", {"a", "c"}, "c W a");
  ExpectReads("there is a state where b and c are both true", {"b", "c"},
              "F (b & c)");
  ExpectReads("c is true at every other step", {"c"},
              "G ((c -> X !c) & (!c -> X c))");
  ExpectReads("either b or c eventually holds forever", {"b", "c"},
              "F G b | F G c");
  ExpectReads("whenever b is true, c was true in the previous step", {"b", "c"},
              "G (X b -> c)");
  ExpectReads("b holds at all future times", {"b"}, "G b");
  ExpectReads("c holds if and only if b held in the previous step", {"b", "c"},
              "G (X c <-> b)");
  ExpectReads("whenever a holds and b does not hold, c holds", kABC,
              "G ((a & !b) -> c)");
  ExpectReads("whenever a holds, either b or c holds in the next step", kABC,
              "G (a -> X (b | c))");
}

TEST(ReaderTest, ResponsesNecessaryConditionsAndCountedStates) {
  ExpectReads("b is always followed by c", {"b", "c"}, "G (b -> F c)");
  ExpectReads("a is always followed eventually by b or c", kABC,
              "G (a -> F (b | c))");
  ExpectReads("c is immediately followed by b", {"b", "c"}, "G (c -> X b)");
  ExpectReads("b never holds unless c holds", {"b", "c"}, "G (b -> c)");
  ExpectReads("b holds continuously until c holds", {"b", "c"}, "b U c");
  ExpectReads("c must hold in the first three steps", {"c"}, "c & X c & X X c");
  ExpectReads("b is true at least once and c is true at least once", {"b", "c"},
              "F b & F c");
  ExpectReads("b is true at most two times", {"b"}, "!F (b & X F (b & X F b))");
  ExpectReads("c holds in at least three states", {"c"},
              "F (c & X F (c & X F c))");
  // A mission's sequence keeps "followed by".
  ExpectReads("visit b followed by c", {"b", "c"}, "F (b & F c)");
}

TEST(ReaderTest, TimeCountedFromTheClauseBeforeAndFramedRules) {
  ExpectReads(
      "whenever a holds, it is false in the next state and true again in the "
      "state after that",
      {"a"}, "G (a -> (X !a & X X a))");
  ExpectReads(
      "whenever a holds, b holds in the next step and c holds two steps after "
      "that",
      kABC, "G (a -> (X b & X X X c))");
  ExpectReads("globally if a holds then c holds until b holds", kABC,
              "G (a -> (c U b))");
  ExpectReads(
      "it eventually holds that if a is true then it always holds that b is "
      "true",
      kAB, "F (a -> G b)");
  ExpectReads("a is true until b is true or c is true", kABC, "a U (b | c)");
  ExpectReads("b can only happen if a happened before", kAB, "!b W a");
}

TEST(ReaderTest, ClausesAnchoredAtTheStepBefore) {
  ExpectReads("a holds until b holds, after which c is always true", kABC,
              "a U (b & G c)");
  ExpectReads("sooner or later a holds and from then on b is always true", kAB,
              "F (a & G b)");
  ExpectReads("b is true and c is not", {"b", "c"}, "b & !c");
  ExpectReads("c becomes true and stays true", {"c"}, "F G c");
  ExpectReads("b is true now and false in the next state", {"b"}, "b & X !b");
  // "beforehand": strictly earlier.
  ExpectReads("if b ever holds, a must have held beforehand", kAB,
              "!b W (a & !b)");
}

TEST(ReaderTest, BuildingNavigation) {
  ExpectReads("go to a and remain there", {"a"}, "F G a");
  ExpectReads("without ever entering b, go to a and then c", kABC,
              "F (a & F c) & G !b");
  ExpectReads("first go to a, next fly to b", kAB, "F (a & F b)");
  EXPECT_TRUE(InTop("take a to b", kAB, "F (a & F b)", 4));
  ExpectReads("visit b, but only after a", kAB, "(!b U a) & F b");
  ExpectReads("once you are in a, go to b", kAB, "F (a & F b)");
  ExpectReads("fly to a, then b, then c, then d, staying away from h",
              {"a", "b", "c", "d", "h"}, "F (a & F (b & F (c & F d))) & G !h");
}

// The four classes the previous scorer got wrong, several phrasings per
// meaning (sentences written for these tests, not training rows).
TEST(ReaderTest, LongMissionsEndingInAReturnAreSequences) {
  // A return as the last step is a step, not the strictly ordered pattern.
  ExpectReads("fly to a, then b, then c, and then come back to d", kABCD,
              "F (a & F (b & F (c & F d)))");
  ExpectReads("go to a, then b, and afterwards return to c", kABC,
              "F (a & F (b & F c))");
  ExpectReads("climb to a, enter b, visit c and after that go back to d", kABCD,
              "F (a & F (b & F (c & F d)))");
  // A forbidden return still asks for the strict order.
  EXPECT_FALSE(testing::EquivalentLtlf(
      Top("visit a then b and never return to a", kAB), "F (a & F b)"));
}

TEST(ReaderTest, FrontedBeforeIsASequence) {
  // "before b, <mission>": the mission comes first; b is not forbidden
  // earlier (the drone corpora's reading of "a before going to b").
  ExpectReads("before heading to c, go to a", {"a", "c"}, "F (a & F c)");
  ExpectReads("before you enter b, fly over a", kAB, "F (a & F b)");
  ExpectReads("prior to reaching c, visit a and then b", kABC,
              "F (a & F (b & F c))");
  ExpectReads("go to a before going to b", kAB, "F (a & F b)");
  // Negated, it is the precedence.
  ExpectReads("do not enter b before going to a", kAB, "!b U a");
}

TEST(ReaderTest, OnceYouAreThereIsASequence) {
  ExpectReads("once you are on a, go to b", kAB, "F (a & F b)");
  ExpectReads("once you are inside a, head over to b", kAB, "F (a & F b)");
  ExpectReads("once the drone gets to a, fly to b", kAB, "F (a & F b)");
  ExpectReads("after you are in a, proceed to b and then c", kABC,
              "F (a & F (b & F c))");
  // An obligation stays the datasets' standing rule.
  ExpectReads("once you go to a you must go to b", kAB, "G (a -> F b)");
}

// A hold without a bound holds throughout; a landmark named only as
// forbidden before the goal is no goal.
TEST(ReaderTest, UnboundedHoldsAndForbiddenFirsts) {
  ExpectReads("go to a but remain on b", kAB, "F a & G b");
  ExpectReads("head to a, but never move outside of b", kAB, "F a & G b");
  ExpectReads("without stepping outside of b, go to a", kAB, "F a & G b");
  // "through" orders only the places of its own clause.
  ExpectReads("avoid passing through b until you pass through a", kAB,
              "!b U a");
  ExpectReads("go to a and never leave b", kAB, "F a & G b");
  ExpectReads("reach a without ever exiting b", kAB, "F a & G b");
  ExpectReads("stay at b until you reach a", kAB, "b U a");
  ExpectReads("head to a, but do not pass through b first", kAB, "!b U a");
  ExpectReads("go to a but do not enter b first", kAB, "!b U a");
}

TEST(ReaderTest, BoundedResponsesAndNestedConditions) {
  ExpectReads("whenever a, b within the next two steps", kAB,
              "G (a -> (X b | X X b))");
  ExpectReads("every time a is true, b is true within three steps", kAB,
              "G (a -> (X b | X X b | X X X b))");
  ExpectReads("whenever a holds, if b holds then c holds in the next step",
              kABC, "G (a -> (b -> X c))");
  ExpectReads("if a is true, then if b is true, c is true as well", kABC,
              "a -> (b -> c)");
}

// Every reading of many generated sentences parses and names only the
// sentence's atoms.
TEST(ReaderTest, StatementsAndPropertiesSideBySide) {
  // Sentences that do not refer back are statements of their own; one that
  // does ("on your way", "then") continues the one before it.
  ExpectReads(
      "it always holds that if a is true then b is true. c is not true until "
      "a and b are true",
      kABC, "G (a -> b) & (!c U (a & b))");
  ExpectReads("go to a. avoid b at all times.", kAB, "F a & G !b");
  ExpectReads("reach a. do not touch b on your way.", kAB, "!b U a");
  ExpectReads("go to a. then go to b.", kAB, "F (a & F b)");
  // A frame of its own after "and" starts a statement.
  ExpectReads(
      "it always holds that if a is true then b is false in the next state, "
      "and it always holds that if b is true then a is true",
      kAB, "G (a -> X !b) & G (b -> a)");
  // ", and" between two properties conjoins them; it orders missions.
  ExpectReads(
      "a is true until b is true or c is true, and c is true eventually", kABC,
      "(a U (b | c)) & F c");
  ExpectReads("a remains true until b becomes true, and b does become true",
              kAB, "a U b");
  ExpectReads(
      "whenever a is true, b is true until c is true and c is true if "
      "b is true",
      kABC, "G (a -> ((b U c) & (b -> c)))");
  // A time before a frame is the outermost operator.
  ExpectReads(
      "in the next state, it is always the case that if a is true "
      "then eventually b is true",
      kAB, "X G (a -> F b)");
  ExpectReads("if a is false then b is true, otherwise c is true", kABC,
              "(!a -> b) & (a -> c)");
  // A reaction with a second time is no prompt reaction.
  ExpectReads(
      "if a is true then in the next state a is false and eventually "
      "b is true",
      kAB, "a -> X (!a & F b)");
  // A clause that opens with its verb shares the main clause's subject; a
  // stay after a step holds from it on.
  ExpectReads("b is false until a holds, and then becomes true", kAB,
              "!b U (a & F b)");
  ExpectReads("a becomes true and then stays true", {"a"}, "F (a & G a)");
  // "..., and before that a": a first.
  ExpectReads("b holds at some point, and before that a holds", kAB,
              "F b & (!b U a)");
  ExpectReads("go to b, but before that go to a", kAB, "F (a & F b)");
  // A guard on the way to an earlier step is that step's.
  ExpectReads(
      "go to a first and then b, and do not pass through c on the way to a",
      kABC, "(!c U a) & F (a & F b)");
  ExpectReads("go to a, then b, but stay out of c until you have reached b",
              kABC, "!c U (a & (!c U b))");
  // A closing "after that" orders its clause; "set foot in" is a visit.
  ExpectReads("a holds at some point, and b eventually holds after that", kAB,
              "F (a & F b)");
  ExpectReads("go to a, but visit b first, do not set foot in a before that",
              kAB, "F a & (!a U b)");
  // (Only its own clause goes first: the avoidance after it is the trip's.)
  ExpectReads(
      "deliver to a, but before that, pick up the parcel at b, and keep away "
      "from c the entire trip",
      kABC, "F (b & F a) & G !c");
  ExpectReads("go to a. you are not allowed to go into b before that.", kAB,
              "!b U a");
  ExpectReads("go to a, but on your way there, stay out of b", kAB, "!b U a");
  // A run of steps is no count of visits; a state reached is a time.
  // "no further", "no more": like "again", from the next step.
  ExpectReads("once a is true, no further a is true until b is true", kAB,
              "G (a -> X (!a U b))");
  ExpectReads("p must never happen twice in a row", {"p"}, "G !(p & X p)");
  ExpectReads("eventually it stops p", {"p"}, "F G !p");
  // "them", "they": the places of the clause before.
  ExpectReads(
      "a and b never occur at the same time but one of them holds in "
      "every time step",
      kAB, "G !(a & b) & G (a | b)");
  // "a and b are false" denies each; "not both" the pair.
  ExpectReads("a and b are never both false", kAB, "G (a | b)");
  ExpectReads("a and b are false", kAB, "!a & !b");
  // A condition that never holds is one of the whole trace.
  ExpectReads("if a never holds, then b always holds", kAB, "G !a -> G b");
  // Denied over the next steps, it holds in none.
  ExpectReads("whenever a holds, b does not hold in the next two steps", kAB,
              "G (a -> (!b & X !b))");
  // "and never afterwards": the subject's own step comes first.
  ExpectReads("a must hold in the first step and never afterwards", {"a"},
              "a & X G !a");
  // "never ... when b" is at b's steps; "disabled" is a value.
  ExpectReads("the pump is never on when the tank is empty", {"pump", "empty"},
              "G (empty -> !pump)");
  ExpectReads("a is enabled exactly when b is disabled", kAB, "G (a <-> !b)");
  // Times counted from the clause before, alternatives of time, strictly
  // later steps, and values that differ.
  ExpectReads(
      "whenever a holds, b holds in the next step and c holds in the "
      "step after",
      kABC, "G (a -> (X b & X X c))");
  ExpectReads("if a holds, then b holds in the next step or in the step after",
              kAB, "a -> (X b | X X b)");
  ExpectReads("whenever a holds, b holds at some later step", kAB,
              "G (a -> X F b)");
  ExpectReads("whenever the signals a and b differ, c holds", kABC,
              "G (!(a <-> b) -> c)");
  ExpectReads("the system eventually reaches a state from which p always holds",
              {"p"}, "F G p");
  ExpectReads("the system never reaches a state where p holds and q does not",
              {"p", "q"}, "G !(p & !q)");
  ExpectReads("a holds until b, and b holds until c", kABC,
              "(a U b) & (b U c)");
  // An exception is no conjunction; a count after its comma is its clause's.
  ExpectReads("you can go anywhere but a, b, and c", kABC,
              "G !a & G !b & G !c");
  ExpectReads("visit a, an infinite number of times", {"a"}, "G F a");
}

// A speaker's self-correction is carried out before reading.
TEST(ReaderTest, SelfCorrections) {
  ExpectReads("go to c, no wait, a first", kAC, "F (a & F c)");
  ExpectReads("head to a, sorry, I meant b", kAB, "F b");
  ExpectReads("visit a, or rather b, and avoid c", kABC, "F b & G !c");
  ExpectReads("go to a, then b, no wait, b first, then a", kAB, "F (b & F a)");
  // What follows a colon and names every placeholder again restates.
  ExpectReads(
      "a holds when b is true: at every step where b is true, a is true in the "
      "next step",
      kAB, "G (b -> X a)");
  // Taken back with no landmark before it: the correction in its place.
  ExpectReads("go to the lobby, no sorry, I meant a", {"a"}, "F a");
  // A correction that opens with a connective replaces that clause.
  ExpectReads("a holds whenever b holds. correction: whenever b or c holds",
              kABC, "G ((b | c) -> a)");
  // No marker, no change; a correction that names nothing is left alone.
  ExpectReads("go to a, then b", kAB, "F (a & F b)");
  ExpectReads("go to a, no wait, hurry", {"a"}, "F a");
}

// Requirement English: "shall", "never ... without", "at any time" in a
// condition, a period of the clock.
TEST(ReaderTest, RequirementsAndPeriods) {
  ExpectReads("a shall eventually be followed by b", kAB, "G (a -> F b)");
  ExpectReads("a is never true without b", kAB, "G (a -> b)");
  ExpectReads("inspect a, and if b is true at any time, go to c", kABC,
              "F a & G (b -> F c)");
  ExpectReads("every hour or so, check on a", {"a"}, "G F a");
  // A value that drops goes low; "a with b" denied is the pair.
  ExpectReads("whenever a is high, it stays high until b drops", kAB,
              "G (a -> (a U !b))");
  ExpectReads("a with b must be impossible at any time", kAB, "G !(a & b)");
  // "or it ...": the subject again; "stop trying to a" stops a.
  ExpectReads("a will never be true or it will keep being true forever", {"a"},
              "G !a | G a");
  ExpectReads("eventually, it will stop trying to a", {"a"}, "F G !a");
  ExpectReads("a is occasionally true forever", {"a"}, "G F a");
  // An end that need not come: "allowed never to", "though … might never",
  // "unless and until"; "stay in a unless b" is weak too.
  ExpectReads(
      "a never happens before b does, and b is allowed never to "
      "happen at all",
      kAB, "!a W b");
  ExpectReads("a is forbidden until b holds, though b might never hold", kAB,
              "!a W b");
  ExpectReads("a remains true unless and until b occurs", kAB, "a W b");
  ExpectReads("stay in a unless b calls you", kAB, "a W b");
  ExpectReads(
      "a keeps holding until b arrives, and it may hold forever if "
      "none arrives",
      kAB, "a W b");
  // "every x that a ... must ...": each a triggers; "and keep V-ing" keeps
  // the subject before.
  ExpectReads(
      "every packet that a on the port must sooner or later be either b or c",
      kABC, "G (a -> F (b | c))");
  ExpectReads("whenever a holds, b holds and keeps holding until c holds", kABC,
              "G (a -> (b U c))");
  // "from the second state onward" is a step later; "in that same step"
  // is a state.
  ExpectReads("from the second state onward, a holds at every state", {"a"},
              "X G a");
  ExpectReads("whenever a is true, b must sound in that same step", kAB,
              "G (a -> b)");
  // A value over steps with its predicate elided.
  ExpectReads("a holds, then in the next step b, and in the step after c", kABC,
              "a & X (b & X c)");
  // Two values kept until one end: the until takes both.
  ExpectReads("a stays true and b stays on until c holds", kABC, "(a & b) U c");
  // A closing "unless" after a condition is its exception.
  ExpectReads(
      "a holds at the next step whenever b is true, unless c is "
      "already true",
      kABC, "G ((b & !c) -> X a)");
  ExpectReads("a must never hold, and every b is answered with c", kABC,
              "G !a & G (b -> F c)");
  ExpectReads("go to a every few minutes", {"a"}, "G F a");
  ExpectReads("fly to a and hold your position there", {"a"}, "F G a");
}

TEST(ReaderTest, DeniedPairsAndNegatedFrames) {
  // A frame that denies the whole statement.
  ExpectReads("it never happens that a holds and b holds", kAB, "G !(a & b)");
  ExpectReads("it is never true that a is on", {"a"}, "G !a");
  ExpectReads("it is false that a holds in the next step", {"a"}, "!X a");
  // Denied at one time: the pair, not each ("both" after the pair says
  // so too; "both" before it lists them).
  ExpectReads("a must not be true and b true in the same step", kAB,
              "G !(a & b)");
  ExpectReads("the arm can never c and d simultaneously", kABCD, "G !(c & d)");
  ExpectReads("a and b are never both true", kAB, "G !(a & b)");
  ExpectReads("stay away from both a and b", kAB, "G !a & G !b");
  ExpectReads("go to c but avoid both a and b", kABC, "F c & G !a & G !b");
  // A chain of values over steps goes on past its commas.
  ExpectReads(
      "if a is true now, then it is true in the next state, and true in "
      "the state after, and false in the state after that",
      {"a"}, "a -> (X a & X X a & X X X !a)");
  ExpectReads("b is false in the next step, and true in the step after", {"b"},
              "X !b & X X b");
  // Steps counted from now end a fronted time's scope.
  ExpectReads("b holds three steps from now", {"b"}, "X X X b");
  ExpectReads("in the next step a holds, and two steps from now b holds", kAB,
              "X a & X X b");
  ExpectReads("in the next step a holds, and b holds two steps later", kAB,
              "X (a & X X b)");
  ExpectReads("a holds after exactly two steps", {"a"}, "X X a");
  ExpectReads("a is true in exactly one state", {"a"}, "F a & G (a -> X G !a)");
  ExpectReads("b holds in one of the next three steps", {"b"},
              "X b | X X b | X X X b");
  // "but never both" after its comma is the clause's.
  ExpectReads("a or b is always true, but never both", kAB,
              "G ((a | b) & !(a & b))");
  // A consequent that ends before the condition's own place: the before
  // scope of the condition at some point.
  ExpectReads("if a ever holds, b does not hold before a", kAB,
              "F a -> (!b U a)");
  ExpectReads("in case b eventually happens, c never happens before b", kBC,
              "F b -> (!c U b)");
  ExpectReads("if a holds at some point, b holds at some point before a", kAB,
              "F a -> (!a U (b & !a))");
  ExpectReads("b is false at every step before a", kAB, "!b W a");
  // "b succeeds only after a" states a property of its subject: b need
  // not come ("go to b only after a" must).
  ExpectReads("b succeeds only after a is true", kAB, "!b W a");
  ExpectReads("go to b only after a", kAB, "F b & (!b U a)");
  // A trailing "before that", denied; "strictly later" as an adverb;
  // timing in "followed by"; "from some point on, never"; "every later
  // step"; an "infinitely often" frame; "only while".
  ExpectReads("eventually b holds, and a does not hold before that", kAB,
              "!a U b");
  ExpectReads("c holds, and a holds at some strictly later step", kAC,
              "c & X F a");
  ExpectReads("each b is followed by a in the next step or the step after", kAB,
              "G (b -> (X a | X X a))");
  ExpectReads("each b is followed by a at some strictly later step", kAB,
              "G (b -> X F a)");
  ExpectReads("from some point on, c never holds", {"c"}, "F G !c");
  ExpectReads("once a has held, b is true at every subsequent step", kAB,
              "G (a -> X G b)");
  ExpectReads("infinitely often, b holds and a holds in the following step",
              kAB, "G F (b & X a)");
  ExpectReads("b can only hold while a holds", kAB, "G (b -> a)");
  // "never move away from a" stays in a; "stay away from a" avoids it.
  ExpectReads("do not navigate away from a and go to b", kAB, "F b & G a");
  ExpectReads("stay away from a and go to b", kAB, "F b & G !a");
  // "so does b" takes the whole predicate; an ordinal's unit may be
  // elided after the first.
  ExpectReads("if b holds infinitely often, then so does a", kAB,
              "G F b -> G F a");
  ExpectReads("a holds in the second step and b holds in the third", kAB,
              "X a & X X b");
  // "then" before a fronted time adds nothing to the time's order.
  ExpectReads("b holds, then in the next step a holds", kAB, "b & X a");
  // A closing "never again" denies the rest of the trace.
  ExpectReads("b holds now and never again", {"b"}, "b & X G !b");
  ExpectReads("it is not true that every b is eventually followed by a", kAB,
              "!G (b -> F a)");
  // A state's count is of its steps; a place's of its visits.
  ExpectReads("c holds at least three times", {"c"}, "F (c & X F (c & X F c))");
  ExpectReads("b holds no more than twice", {"b"}, "!F (b & X F (b & X F b))");
  ExpectReads("a is true exactly once", {"a"}, "F a & !F (a & X F a)");
  ExpectReads("b holds at least once before a holds", kAB, "!a W (b & !a)");
  // "while" under a denying frame is "at once"; a leading "while" is a
  // standing condition.
  ExpectReads("it is never the case that a holds while b holds", kAB,
              "G !(a & b)");
  ExpectReads("while a is true, b is true", kAB, "G (a -> b)");
  ExpectReads("whilst a is on, b must be off", kAB, "G (a -> !b)");
}

TEST(ReaderTest, OwnTimesSubjectsAndSteps) {
  // A clause with a time of its own is no goal the until waits for.
  ExpectReads("a holds until b holds, or c holds at every step", kABC,
              "(a U b) | G c");
  // "from the moment a holds": once a holds; "for good" is forever.
  ExpectReads("from the moment a holds, b is false forever", kAB,
              "G (a -> G !b)");
  ExpectReads("eventually a becomes false for good", {"a"}, "F G !a");
  // An until whose goal is said not to be required is weak.
  ExpectReads(
      "b stays true until c occurs, although c is not required to "
      "ever occur",
      kBC, "b W c");
  // An event denied at that same step is a state then, not an avoidance;
  // a clause opening with its verb shares the consequent's subject.
  ExpectReads(
      "whenever a is asserted, b is not asserted in that same step, "
      "and c holds until b is asserted",
      kABC, "G (a -> (!b & (c U b)))");
  ExpectReads(
      "whenever a occurs, b does not occur in that same step but "
      "occurs at some later step",
      kAB, "G (a -> (!b & X F b))");
  // Robot steps: a patrol repeats; staying at the place just reached is
  // for good from then on; a trailing "afterwards" orders the steps.
  ExpectReads("patrol a, b and c continuously", kABC, "G F a & G F b & G F c");
  ExpectReads("head to b through a, then stay at b", kAB, "F (a & F G b)");
  ExpectReads("go to a, then b, and then stay at b", kAB, "F (a & F G b)");
  ExpectReads("walk along a to b", kAB, "F (a & F b)");
  ExpectReads(
      "go to a and come back to b afterwards, staying off c the "
      "whole time",
      kABC, "F (a & F b) & G !c");
}

TEST(ReaderTest, EverConditionsAndLaterSteps) {
  // "ever" in a condition whose consequent speaks of no step of its own
  // is a property of the trace; one that refers back is a rule.
  ExpectReads("if a ever holds, then b holds at some point", kAB, "F a -> F b");
  ExpectReads("if a ever holds, b holds at the same time", kAB, "G (a -> b)");
  ExpectReads("if a is ever true, b becomes true afterwards", kAB,
              "G (a -> F b)");
  // A later step after a comma is strictly later, as after "and".
  ExpectReads("eventually a holds, at some later step b holds", kAB,
              "F (a & X F b)");
  ExpectReads("eventually a holds and at some later step b holds", kAB,
              "F (a & X F b)");
  ExpectReads(
      "eventually a holds, at some later step b holds, and at some "
      "later step c holds",
      kABC, "F (a & X F (b & X F c))");
}

TEST(ReaderTest, PropertiesBesideAConditionsConsequent) {
  // A property opening with "always" after a consequent stands beside the
  // rule; "eventually" may be the response's.
  ExpectReads("if a holds then b holds, and always c holds", kABC,
              "(a -> b) & G c");
  ExpectReads("whenever a holds, b holds, and eventually c holds", kABC,
              "G (a -> (b & F c))");
  // A sentence opening with "and" and a time of its own is a property of
  // the trace; an opening "eventually" before a list of states is one
  // state of all ("a and b are eventually true" may be each).
  ExpectReads("if a holds then b holds. and eventually a and b are true", kAB,
              "(a -> b) & F (a & b)");
  ExpectReads("a and b are eventually true", kAB, "F a & F b");
}

TEST(ReaderTest, UntilsOfPropertiesAndChainedSteps) {
  // An until waits for a property of its own time, or for another until;
  // "until a point from which" is "until".
  ExpectReads("a holds until b holds forever", kAB, "a U G b");
  ExpectReads("a holds until b holds until c holds", kABC, "a U (b U c)");
  ExpectReads("a holds until a point from which b holds until c holds", kABC,
              "a U (b U c)");
  // A counted step of "exactly one of".
  ExpectReads(
      "each time a holds, exactly one of b and c holds in the next "
      "step",
      kABC, "G (a -> X ((b | c) & !(b & c)))");
  ExpectReads("exactly one of a and b is true at all times", kAB,
              "G ((a | b) & !(a & b))");
  // "the step after that" counts from a fronted time phrase too, and
  // within an opening one's scope from there.
  ExpectReads(
      "a holds, then in the next step b holds, and in the step after "
      "that c holds",
      kABC, "a & X b & X X c");
  ExpectReads("in the next step b holds, and in the step after that c holds",
              kBC, "X b & X X c");
  // A place avoided until another, then a third.
  ExpectReads("avoid a until b, then go to c", kABC, "!a U (b & F c)");
}

TEST(ReaderTest, RequirementsAndFairness) {
  // A requirement's "shall" makes the bare "if" a standing rule; "must not
  // be true" is false then ("must never" avoids for good).
  ExpectReads("if a is true, b shall be true in the next step", kAB,
              "G (a -> X b)");
  ExpectReads("if a holds then b must not be true", kAB, "a -> !b");
  ExpectReads("whenever a holds, b shall not be true", kAB, "G (a -> !b)");
  ExpectReads("b must never be true", {"b"}, "G !b");
  // A requirement's response is a state then; a motion is a goal.
  ExpectReads("the system shall raise a whenever b holds", kAB, "G (b -> a)");
  ExpectReads("the robot shall go to a", {"a"}, "F a");
  // "every process that is a infinitely often gets b infinitely often".
  ExpectReads(
      "every process that is a infinitely often gets its b "
      "infinitely often",
      kAB, "G F a -> G F b");
}

TEST(ReaderTest, QuantifiedListsAndBaseFormHolds) {
  // "any of" a list is one of them, its commas included.
  ExpectReads("if any of a, b and c is true, d is true", kABCD,
              "(a | b | c) -> d");
  ExpectReads(
      "if any of a, b, c is true, d will be true at some point and "
      "stay true thereafter",
      kABCD, "(a | b | c) -> F (d & G d)");
  ExpectReads("never visit any of a and b", kAB, "G !a & G !b");
  // A hold in its base form after a modal goes on from the change.
  ExpectReads("d will become true and remain true", {"d"}, "F (d & G d)");
  ExpectReads("go to a and stay in a", kAB, "F G a");
  ExpectReads("fly to a and hover there", kAB, "F G a");
  ExpectReads("drive to a and park there", kAB, "F G a");
  // "at the very start" is the first step.
  ExpectReads("if a holds at the very start then b holds in the next state",
              kAB, "a -> X b");
}

TEST(ReaderTest, ValuesNowAndAfterwards) {
  // A value now and the other one afterwards: from the next step on (it
  // was read as a visit, or as both values at once).
  ExpectReads("a is true now and false afterwards", {"a"}, "a & X G !a");
  ExpectReads("a is false initially and true thereafter", {"a"}, "!a & X G a");
  ExpectReads("a is true, after which a is false forever", {"a"}, "a & X G !a");
  // The same value from the step on.
  ExpectReads("a becomes true and stays true forever", {"a"}, "F G a");
  // "there is a step after which": from some point on.
  ExpectReads("there is a step after which a never holds", {"a"}, "F G !a");
  ExpectReads("there is a point from which a holds forever", {"a"}, "F G a");
}

TEST(ReaderTest, PlainDenialsAlternationAndRepeatedTogether) {
  // A plain denial after "when" / "whenever" / "if" is at that step; a
  // motion and "never" keep the avoidance from then on.
  ExpectReads("when a is true, b shall not sound", kAB, "G (a -> !b)");
  ExpectReads("whenever a holds, b must not occur", kAB, "G (a -> !b)");
  ExpectReads("if you visit a, you can not visit b", kAB, "G (a -> X G !b)");
  // "in alternation"; "simultaneously infinitely often".
  ExpectReads("a and b hold in alternation", kAB,
              "G ((a -> X b) & (b -> X a))");
  ExpectReads("a and b are true simultaneously infinitely often", kAB,
              "G F (a & b)");
}

TEST(ReaderTest, APlaceholdersOwnVerb) {
  // "the alarm sounds" lifted to "a sounds": the placeholder holds; the
  // verbs the reader reads for themselves keep their meaning.
  ExpectReads("a sounds at least twice, and b is never true", kAB,
              "F (a & X F a) & G !b");
  ExpectReads("a rings infinitely often", {"a"}, "G F a");
  ExpectReads("a eventually stops", {"a"}, "F G !a");
  // "it keeps sounding": the pronoun is the condition's placeholder.
  ExpectReads("each time a sounds, it keeps sounding until b is pressed", kAB,
              "G (a -> (a U b))");
  ExpectReads("whenever a holds and b does not hold, c holds", kABC,
              "G ((a & !b) -> c)");
}

TEST(ReaderTest, ReturnsAndAvoidancesOfTheirOwnTime) {
  // A return is a later step by its verb.
  ExpectReads("go to a and come back to b", kAB, "F (a & F b)");
  ExpectReads("please go to a, grab something, and return to b", kAB,
              "F (a & F b)");
  // The time of an avoidance is its own: b is reached once.
  ExpectReads("avoid a at all times and reach b", kAB, "G !a & F b");
  ExpectReads("avoid a all the time and go to b", kAB, "G !a & F b");
}

TEST(ReaderTest, NegatedConditionsAreConditions) {
  // A condition that denies its placeholder is no avoidance pattern
  // ("if you visit a, do not visit b" negates the consequent); an order on
  // a state is checked once, now, and "whenever" reacts at every step.
  ExpectReads("if a is not true, go to b", kAB, "!a -> F b");
  ExpectReads("if a is not true go to b", kAB, "!a -> F b");
  ExpectReads("whenever a isnt sounding, return to b", kAB, "G (!a -> F b)");
  ExpectReads("if a is not true, do not enter b", kAB, "!a -> G !b");
  ExpectReads("if a is true, go into b, otherwise go to c", kABC,
              "(a -> F b) & (!a -> F c)");
  ExpectReads("if you see a, go to b", kAB, "G (a -> F b)");
  // An order unless a state holds: if it does not, now; "do not go to a
  // unless you have visited b" still orders the visits.
  ExpectReads("go to a unless b is true", kAB, "!b -> F a");
  ExpectReads("do not go to a unless you have visited b", kAB, "!a U b");
  // A statement about values is no mission pattern (no "F", no future
  // avoidance).
  ExpectReads("if you a then you are b", kAB, "G (a -> b)");
  ExpectReads(
      "at some point a is true and from that point on b is never "
      "true",
      kAB, "F (a & G !b)");
  // The consequent's negation is still the avoidance.
  ExpectReads("if you go to a you can never go to b after that", kAB,
              "G (a -> X G !b)");
}

TEST(ReaderTest, EveryFormulaParsesAndNamesOnlyKnownAtoms) {
  const std::vector<std::string> atoms = {"a", "b",       "c",    "d",
                                          "h", "request", "grant"};
  const std::vector<std::string> words = {"go",
                                          "to",
                                          "visit",
                                          "then",
                                          "and",
                                          "after",
                                          "before",
                                          "until",
                                          "unless",
                                          "never",
                                          "avoid",
                                          "always",
                                          "if",
                                          "whenever",
                                          "once",
                                          "you",
                                          "reach",
                                          "stay",
                                          "at",
                                          "keep",
                                          "through",
                                          "via",
                                          "from",
                                          "without",
                                          "but",
                                          "not",
                                          "do",
                                          "leave",
                                          "holds",
                                          "happens",
                                          "next",
                                          "right",
                                          "twice",
                                          "at most",
                                          "exactly",
                                          "times",
                                          "infinitely",
                                          "often",
                                          "otherwise",
                                          ",",
                                          "finally",
                                          "together",
                                          "eventually",
                                          "each",
                                          "is",
                                          "followed",
                                          "by",
                                          "while",
                                          "releases",
                                          "within",
                                          "two",
                                          "steps",
                                          "later",
                                          "one of",
                                          "or",
                                          "at most one",
                                          "from some point on",
                                          "forever",
                                          "have",
                                          "before",
                                          "up to and including",
                                          "stay there",
                                          "first",
                                          "take",
                                          "at all times",
                                          "in the next state"};
  std::mt19937 rng(7);
  int read = 0;
  for (int n = 0; n < 3000; ++n) {
    std::string text;
    const int len = 2 + static_cast<int>(rng() % 14);
    for (int k = 0; k < len; ++k) {
      if (rng() % 3 == 0) {
        text += atoms[rng() % atoms.size()];
      } else {
        text += words[rng() % words.size()];
      }
      text += ' ';
    }
    auto r = TranslateLifted(text, atoms);
    if (!r) {
      EXPECT_EQ(r.error().reason, "translate.no_translation") << text;
      continue;
    }
    ++read;
    for (const Candidate& c : *r) {
      ltl::FormulaFactory factory;
      auto f = ltl::ParseFormula(factory, c.formula);
      ASSERT_TRUE(f.has_value()) << text << " -> " << c.formula;
      ltl::ForEachNode(*f, [&](ltl::Formula node) {
        if (node.op() != ltl::Op::kAtom) return;
        EXPECT_NE(std::find(atoms.begin(), atoms.end(), node.name()),
                  atoms.end())
            << text << " -> " << c.formula;
        EXPECT_NE(text.find(node.name()), std::string::npos)
            << text << " -> " << c.formula;
      });
    }
  }
  EXPECT_GT(read, 1500);
}

TEST(ReaderTest, DeterministicList) {
  const std::string text = "once you reach a, go to b, then c but never d";
  auto x = TranslateLifted(text, kABCD);
  auto y = TranslateLifted(text, kABCD);
  ASSERT_TRUE(x && y);
  ASSERT_EQ(x->size(), y->size());
  for (std::size_t i = 0; i < x->size(); ++i) {
    EXPECT_EQ((*x)[i].formula, (*y)[i].formula);
    EXPECT_EQ((*x)[i].score, (*y)[i].score);
  }
}

std::vector<TranslatorExample> SmallTrainingSet() {
  return {
      {"go to a then b", {"a", "b"}, "F (a & F b)"},
      {"visit b after a", {"b", "a"}, "F (a & F b)"},
      {"never go to a", {"a"}, "G !a"},
      {"avoid b until you reach a", {"b", "a"}, "!b U a"},
      {"go to a without touching b", {"a", "b"}, "!b U a"},
      {"keep visiting a", {"a"}, "G F a"},
      {"go to a, then b, always avoiding c",
       {"a", "b", "c"},
       "F (a & F b) & G !c"},
      {"whenever a happens b must hold right after",
       {"a", "b"},
       "G (a -> X b)"},
  };
}

TEST(TranslatorScorerTest, TrainingIsReproducibleAndLearns) {
  const std::vector<TranslatorExample> examples = SmallTrainingSet();
  TranslatorTrainingOptions options;
  options.seed = 5;
  options.epochs = 20;
  auto a = TrainTranslatorScorer(examples, options);
  auto b = TrainTranslatorScorer(examples, options);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(TranslatorWeightsToJson(a->weights),
            TranslatorWeightsToJson(b->weights));
  EXPECT_EQ(a->examples, 8);
  EXPECT_GE(a->top1_trained, a->top1_untrained);
  EXPECT_EQ(a->top1_trained, a->reachable);
  options.seed = 6;
  auto c = TrainTranslatorScorer(examples, options);
  ASSERT_TRUE(c.has_value());
  EXPECT_NE(TranslatorWeightsToJson(a->weights),
            TranslatorWeightsToJson(c->weights));
  // The file format round-trips.
  auto parsed = ParseTranslatorWeights(TranslatorWeightsToJson(a->weights));
  ASSERT_TRUE(parsed.has_value());
  EXPECT_EQ(parsed->weights, a->weights.weights);
}

// A weighted example counts as that many copies of itself would in one
// step: the weights move, and weight 1 is the unweighted training.
TEST(TranslatorScorerTest, ExampleWeightsScaleTheirPull) {
  std::vector<TranslatorExample> examples = SmallTrainingSet();
  TranslatorTrainingOptions options;
  options.epochs = 10;
  auto plain = TrainTranslatorScorer(examples, options);
  for (TranslatorExample& e : examples) e.weight = 1;
  auto ones = TrainTranslatorScorer(examples, options);
  examples.back().weight = 4;
  auto weighted = TrainTranslatorScorer(examples, options);
  ASSERT_TRUE(plain && ones && weighted);
  EXPECT_EQ(TranslatorWeightsToJson(plain->weights),
            TranslatorWeightsToJson(ones->weights));
  EXPECT_NE(TranslatorWeightsToJson(plain->weights),
            TranslatorWeightsToJson(weighted->weights));
}

TEST(TranslatorScorerTest, BadWeightsAreAnError) {
  auto bad = ParseTranslatorWeights(R"({"features": ["x"], "weights": []})");
  ASSERT_FALSE(bad.has_value());
  EXPECT_EQ(bad.error().reason, "translator.bad_weights");
  EXPECT_FALSE(ParseTranslatorWeights("[1, 2]").has_value());
}

}  // namespace
}  // namespace selp::translate
