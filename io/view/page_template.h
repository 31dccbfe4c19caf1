// The viewer page: viewer/template.html with the three.js bundle of viewer/src/ inlined, made at
// build time by viewer/build.mjs (page_template.cc is generated in the build folder). The page
// holds kPageDataMarker once, inside <script id="cfswarm-data" type="application/json">: the
// replay writer puts the log there, the live server a {"mode": "live"} stub.
#pragma once

#include <string>
#include <string_view>

namespace cfswarm {

std::string PageTemplate();

inline constexpr std::string_view kPageDataMarker = "/*CFSWARM_DATA*/";

}  // namespace cfswarm
