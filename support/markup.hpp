#pragma once
// Text placed in HTML reports and SVG plots: the five characters markup gives a meaning
// escaped (valid in XML and HTML, in text and in quoted attributes), and control characters
// that XML 1.0 forbids replaced by spaces.

#include <string>
#include <string_view>

namespace passplan {

std::string escape_markup(std::string_view text);

} // namespace passplan
