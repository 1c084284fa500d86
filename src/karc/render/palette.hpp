// Robot colours shared by the SVG and HTML renderers, so robot i looks the same in both.
#pragma once

#include <string>

namespace karc {

/// CSS colour of robot i (a 12-colour qualitative palette, then hue steps).
std::string robotColor(int i);

} // namespace karc
