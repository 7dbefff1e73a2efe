/// @file
/// Text for XML documents (the SVG pictures and plots).
#pragma once

#include <string>
#include <string_view>

namespace selp {

/// `text` with &, <, > and " escaped, for element text and attribute values.
std::string EscapeXml(std::string_view text);

}  // namespace selp
