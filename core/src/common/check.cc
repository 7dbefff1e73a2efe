#include "selp/common/check.h"

#include <cstdio>
#include <cstdlib>

namespace selp::internal {

void ThrowCheckFailure(const char* condition, const char* func,
                       const char* file, int line, const std::string& values) {
  std::ostringstream out;
  out << "Failure at " << file << ":" << line << " in " << func
      << "(): condition '" << condition << "' failed.";
  if (!values.empty()) out << " Values:" << values << ".";
  throw std::logic_error(out.str());
}

void AbortDemandFailure(const char* condition, const char* func,
                        const char* file, int line) {
  std::fprintf(stderr,
               "abort: Failure at %s:%d in %s(): condition '%s' failed.\n",
               file, line, func, condition);
  std::abort();
}

}  // namespace selp::internal
