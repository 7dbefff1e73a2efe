#include "selp/draw/automaton_svg.h"

#include <memory>
#include <mutex>

#include <graphviz/cgraph.h>
#include <graphviz/gvc.h>
#include <graphviz/gvplugin.h>

#include "selp/automata/export.h"

// The plugins linked in (libgvplugin_dot_layout, libgvplugin_core).
extern "C" gvplugin_library_t gvplugin_dot_layout_LTX_library;
extern "C" gvplugin_library_t gvplugin_core_LTX_library;

namespace selp::draw {
namespace {

// Graphviz keeps global state (the cgraph error buffer, the layout's
// statics): one context for the process, used under one lock.
std::mutex& GraphvizMutex() {
  static std::mutex mutex;
  return mutex;
}

GVC_t* Context() {
  // Only the dot layout and the core renderers (SVG among them), without
  // demand loading: no plugin config file, no text layout plugin (label
  // sizes come from built-in font metrics, the same on every machine).
  // Never freed: it lives as long as the process.
  static lt_symlist_t plugins[] = {
      {"gvplugin_dot_layout_LTX_library", &gvplugin_dot_layout_LTX_library},
      {"gvplugin_core_LTX_library", &gvplugin_core_LTX_library},
      {nullptr, nullptr}};
  static GVC_t* const context = gvContextPlugins(plugins, 0);
  return context;
}

Error TooLarge(const std::string& what, std::size_t size, std::size_t limit) {
  return Error{ErrorCode::kInvalidArgument,
               "the automaton has " + std::to_string(size) + " " + what +
                   ", more than the " + std::to_string(limit) +
                   " a picture may have; ask for format json or dot instead",
               "automaton.too_large_to_draw",
               {}};
}

}  // namespace

Result<std::string> AutomatonSvg(const automata::Dfa& dfa,
                                 const std::string& name,
                                 const DrawBudget& budget) {
  if (dfa.num_states() > budget.max_states) {
    return Unexpected(TooLarge("states", dfa.num_states(), budget.max_states));
  }
  const std::size_t edges = automata::NumDrawnEdges(dfa);
  if (edges > budget.max_edges) {
    return Unexpected(TooLarge("edges", edges, budget.max_edges));
  }
  const std::string dot = automata::ToPictureDot(dfa, name);

  const std::lock_guard<std::mutex> lock(GraphvizMutex());
  GVC_t* const gvc = Context();
  if (gvc == nullptr) {
    return MakeError(ErrorCode::kInternal, "automaton.draw_failed",
                     "Graphviz could not be initialised");
  }
  const std::unique_ptr<Agraph_t, int (*)(Agraph_t*)> graph(
      agmemread(dot.c_str()), agclose);
  if (graph == nullptr) {
    return MakeError(ErrorCode::kInternal, "automaton.draw_failed",
                     "Graphviz rejected the generated DOT text");
  }
  if (gvLayout(gvc, graph.get(), "dot") != 0) {
    return MakeError(ErrorCode::kInternal, "automaton.draw_failed",
                     "Graphviz's dot layout failed");
  }
  char* data = nullptr;
  unsigned int length = 0;
  const int rendered = gvRenderData(gvc, graph.get(), "svg", &data, &length);
  std::string svg = rendered == 0 && data != nullptr ? std::string(data, length)
                                                     : std::string();
  if (data != nullptr) gvFreeRenderData(data);
  gvFreeLayout(gvc, graph.get());
  if (svg.empty()) {
    return MakeError(ErrorCode::kInternal, "automaton.draw_failed",
                     "Graphviz's SVG renderer is not available");
  }
  return svg;
}

}  // namespace selp::draw
