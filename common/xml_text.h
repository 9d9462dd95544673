// Text for XML attributes and character data: & < > " as entities, everything else as it is.
#pragma once

#include <string>
#include <string_view>

namespace lifeline::common {

std::string xml_escape(std::string_view text);

}  // namespace lifeline::common
