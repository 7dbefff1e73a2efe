#include "bench_tasks.h"

#include <algorithm>

namespace selp::bench {
namespace {

std::string Constraint(std::mt19937_64& rng,
                       const std::vector<std::string>& names) {
  std::vector<std::string> pick = names;
  std::shuffle(pick.begin(), pick.end(), rng);
  const std::string& a = pick[0];
  const std::string& b = pick[1];
  switch (rng() % 5) {
    case 0:
      return "(!" + b + " U " + a + ")";  // a before b
    case 1:
      return "G(" + a + " -> F " + b + ")";  // response
    case 2:
      return "G(" + a + " -> N !" + b + ")";  // not right after
    case 3:
      return "F(" + a + " & F " + b + ")";  // sequenced visit
    default:
      return "(!" + b + " W " + a + ")";  // precedence
  }
}

PlanningTask Task(std::mt19937_64& rng, const std::vector<std::string>& names,
                  int visited, int constraints) {
  PlanningTask task;
  task.props = names;
  std::vector<std::string> goals = names;
  std::shuffle(goals.begin(), goals.end(), rng);
  goals.resize(visited);
  for (std::size_t i = 0; i < goals.size(); ++i) {
    task.formula += (i ? " & F " : "F ") + goals[i];
  }
  for (int c = 0; c < constraints; ++c) {
    task.formula += " & " + Constraint(rng, goals);
  }
  return task;
}

}  // namespace

PlanningTask DroneTask(std::mt19937_64& rng, int rooms, int constraints) {
  std::vector<std::string> names;
  for (int i = 0; i < rooms; ++i) names.push_back("room_" + std::to_string(i));
  return Task(rng, names, rooms, constraints);
}

PlanningTask TabletopTask(std::mt19937_64& rng, int moved, int constraints) {
  static const char* kColors[] = {"red", "green", "blue", "yellow"};
  std::vector<std::string> names;
  for (const char* color : kColors) {
    for (int i = 0; i < 4; ++i) {
      names.push_back(std::string(color) + "_block_" + std::to_string(i));
    }
  }
  return Task(rng, names, moved, constraints);
}

std::vector<std::string> VoteCandidates(std::mt19937_64& rng) {
  // Spellings of one formula (prefix, infix, synonyms), near misses, junk.
  const std::vector<std::string> right = {
      "(!b U a) & F b & G(c -> F d)", "F b & (!b U a) & G(c -> F d)",
      "& U ! b a & F b G i c F d",    "(!b U a) && <>b && [](c -> <>d)",
      "G(!c | F d) & F b & !b U a",   "(~b U a) & F(b) & G(c => F(d))"};
  const std::vector<std::string> wrong = {
      "(!a U b) & F b & G(c -> F d)", "F a & F b & G(c -> F d)",
      "(!b U a) & F b & G(c -> X d)", "(!b U a) & F b"};
  const std::vector<std::string> junk = {"(!b U a & F b", "U a", "b a U"};
  std::vector<std::string> out;
  for (int paraphrase = 0; paraphrase < 20; ++paraphrase) {
    for (int sample = 0; sample < 10; ++sample) {
      const auto roll = rng() % 10;
      if (roll < 7) {
        out.push_back(right[rng() % right.size()]);
      } else if (roll < 9) {
        out.push_back(wrong[rng() % wrong.size()]);
      } else {
        out.push_back(junk[rng() % junk.size()]);
      }
    }
  }
  return out;
}

}  // namespace selp::bench
