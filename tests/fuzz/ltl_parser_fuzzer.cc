// libFuzzer target: the LTL parser in every syntax. An accepted formula must
// print to text that parses back to the same formula (the automaton cache
// relies on it).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "selp/common/check.h"
#include "selp/ltl/parser.h"
#include "selp/ltl/printer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (const selp::ltl::Syntax syntax :
       {selp::ltl::Syntax::kAuto, selp::ltl::Syntax::kPrefix}) {
    selp::ltl::FormulaFactory factory;
    selp::ltl::ParseOptions options;
    options.syntax = syntax;
    const auto formula = selp::ltl::ParseFormula(factory, text, options);
    if (!formula) {
      SELP_DEMAND(!formula.error().reason.empty());
      continue;
    }
    const std::string printed = selp::ltl::ToString(*formula);
    selp::ltl::ParseOptions infix;
    infix.syntax = selp::ltl::Syntax::kInfix;
    const auto again = selp::ltl::ParseFormula(factory, printed, infix);
    SELP_DEMAND(again.has_value());
    SELP_DEMAND(*again == *formula);
  }
  return 0;
}
