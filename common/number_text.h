// The shortest text that reads back as the same double ("0.1", "-1", "1e-09", "nan", "inf"):
// what the CSVs, the generated XML and the error messages write, so a value read back is the
// value written.
#pragma once

#include <string>

namespace lifeline::common {

std::string number_text(double v);

}  // namespace lifeline::common
