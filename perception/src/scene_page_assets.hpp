#pragma once
// The texts view.html is made of, embedded at build time (perception/embed_page.cmake):
// three.js r111 and its OrbitControls from Debian's libjs-three, and the page's own
// template and script (perception/src/page/).
namespace graspga::page_assets {
extern const char kThreeJs[];
extern const char kOrbitControlsJs[];
extern const char kTemplateHtml[];
extern const char kAppJs[];
}  // namespace graspga::page_assets
