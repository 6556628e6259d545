// The report's page template, viewer, style and vendored three.js, compiled
// into the binary (compiler/report/embed.cmake writes their definitions at
// build time), so sdlc needs no files beside it to write a report.
#pragma once
#include <string_view>

namespace sdl::report_assets {

std::string_view page_html();   // page.html: the skeleton with @@SLOT@@ markers
std::string_view viewer_css();  // viewer.css
std::string_view viewer_js();   // viewer.js: decodes the data, builds the scene
std::string_view three_js();    // vendor/three-bundle.min.js: three.js, global THREE

}  // namespace sdl::report_assets
