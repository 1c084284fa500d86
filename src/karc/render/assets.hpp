// Files of src/karc/render/assets (the viewer's markup, style and script), embedded in
// the library at build time by cmake/EmbedAssets.cmake, so that karc needs no data files
// at run time and the assets stay plain HTML/CSS/JS files to edit.
#pragma once

#include <string_view>

namespace karc {

/// The contents of assets/`name`; empty when there is no such file.
std::string_view embeddedAsset(std::string_view name);

} // namespace karc
