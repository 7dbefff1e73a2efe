/// @file
/// Pictures of automata: a DFA laid out by Graphviz's `dot` and rendered as
/// SVG in-process (libgvc/libcgraph, no subprocess). The only module that
/// links Graphviz.
#pragma once

#include <cstddef>
#include <string>

#include "selp/automata/dfa.h"
#include "selp/common/error.h"

namespace selp::draw {

/// The largest automaton drawn: layout time grows quickly with size and a
/// picture of thousands of states cannot be read anyway.
struct DrawBudget {
  std::size_t max_states{200};
  /// Edges are distinct (source, destination) pairs (parallel letters merge).
  std::size_t max_edges{1000};
};

/// The DFA as an SVG document (automata::ToPictureDot's style) titled
/// `name`. Over the budget: kInvalidArgument automaton.too_large_to_draw,
/// its message naming the size and the limit.
///
/// Thread safety: safe to call from any thread; Graphviz is not reentrant,
/// so calls are serialised.
[[nodiscard]] Result<std::string> AutomatonSvg(const automata::Dfa& dfa,
                                               const std::string& name,
                                               const DrawBudget& budget = {});

}  // namespace selp::draw
