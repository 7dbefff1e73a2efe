// English renderings of generated tasks (plan/task_generator.cc) for the
// built-in domains (drone.cc, tabletop.cc): several
// phrasings per pattern family, so that a dataset tests translation rather
// than one template. The phrasing RNG is separate from the stream that draws
// layouts, goals and formulas, so that changing a phrasing never changes a
// task's structure (or the planner weights trained on it).
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "selp/domain/domain.h"

namespace selp::domain::internal {

/// Number of phrasings of `pattern` in the drone (true) or tabletop domain.
int NumPhrasings(const std::string& pattern, bool drone);

/// Phrasing number `variant` (modulo NumPhrasings) of a constraint.
std::string PhraseConstraint(const std::string& pattern, bool drone,
                             const ConstraintArgs& args, int variant);

/// Phrasing number `variant` of the main task over `goals`.
std::string PhraseMainTask(const std::vector<std::string>& goals, bool drone,
                           int variant);
int NumMainPhrasings(bool drone);

}  // namespace selp::domain::internal
