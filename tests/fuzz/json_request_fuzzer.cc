// libFuzzer target: the strict request decoder (ParseJsonBody and
// ObjectReader), as every endpoint uses it. Any input must give a value or
// an Error with a reason, never a crash, a hang or an unbounded answer.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "selp/common/check.h"
#include "selp/common/json_request.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const selp::Result<nlohmann::json> body = selp::ParseJsonBody(text);
  if (!body) {
    SELP_DEMAND(!body.error().reason.empty());
    return 0;
  }
  selp::ObjectReader reader(*body);
  (void)reader.String("formula", true);
  (void)reader.StringArray("props", false);
  (void)reader.Integer("seed", 0, 1 << 30);
  (void)reader.Number("temperature", 0.0, 10.0);
  (void)reader.Bool("verbose");
  if (const nlohmann::json* env = reader.Raw("env", false)) {
    selp::ObjectReader nested(*env, reader.pointer() + "/env");
    (void)nested.String("domain", true);
    (void)nested.Finish();
  }
  const selp::Result<void> done = reader.Finish();
  if (!done) {
    SELP_DEMAND(done.error().violations.size() <= selp::kMaxViolations);
  }
  return 0;
}
