// Generated benchmark formulas in the shape of the paper's domains:
// DroneNav (visit every room, plus ordering constraints) and
// TabletopManip (move a set of blocks, plus constraints), and candidate
// sets for equivalence voting.
#pragma once

#include <random>
#include <string>
#include <vector>

namespace selp::bench {

struct PlanningTask {
  std::vector<std::string> props;  // the one-hot alphabet
  std::string formula;
};

/// `rooms` rooms, "visit all" plus `constraints` ordering constraints drawn
/// from the pattern families (ordered visit, response, no immediate
/// revisit, sequenced visit, precedence).
PlanningTask DroneTask(std::mt19937_64& rng, int rooms, int constraints);

/// 16 blocks; move `moved` of them (F block), plus `constraints`.
PlanningTask TabletopTask(std::mt19937_64& rng, int moved, int constraints);

/// 20 paraphrases x 10 samples: mostly spellings of one constraint-size
/// formula, some wrong translations, some syntax errors.
std::vector<std::string> VoteCandidates(std::mt19937_64& rng);

}  // namespace selp::bench
