// The OpenAPI document bundled from schemas/ at build time; the definition is
// generated into the build tree by cmake/SelpBundleOpenApi.cmake.
#pragma once

#include <string_view>

namespace selp::server::internal {

std::string_view OpenApiDocument();

}  // namespace selp::server::internal
