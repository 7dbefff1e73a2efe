// libFuzzer target: selpd's request-head parser (server/src/http_framing.h).
// Any bytes must give "incomplete", a head within the limits, or a
// rejection with a 4xx status.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <variant>

#include "selp/common/check.h"

#include "http_framing.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  using namespace selp::server::internal;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  HeadLimits limits;
  limits.max_head_bytes = 4096;
  limits.max_header_fields = 16;
  limits.max_request_line_bytes = 1024;
  const HeadParse parsed = ParseRequestHead(text, limits);
  if (const auto* head = std::get_if<RequestHead>(&parsed)) {
    SELP_DEMAND(head->head_bytes <= size);
    SELP_DEMAND(head->headers.size() <= limits.max_header_fields);
    SELP_DEMAND(!head->method.empty() && !head->path.empty());
    SELP_DEMAND(!(head->has_content_length && head->has_transfer_encoding));
  } else if (const auto* error = std::get_if<HeadError>(&parsed)) {
    SELP_DEMAND(error->status >= 400 && error->status < 500);
    SELP_DEMAND(!error->reason.empty());
  }
  return 0;
}
