// libFuzzer target: what a page's capture script reports (browser.h's parse_capture_report) and
// its reading as a scene (page_scene.h): a page runs in the browser, so all of the report's
// numbers are the page's to choose (buffer ids, offsets, strides, counts, index types, sizes).
// A report accepted and read must give a scene whose every index names a vertex it has.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "shadecheck/browser.h"
#include "shadecheck/case_file.h"
#include "shadecheck/page_scene.h"
#include "shadecheck/profile.h"

namespace {
const shadecheck::CaseSpec& the_case() {
  static const shadecheck::CaseSpec c = [] {
    shadecheck::Suite suite = shadecheck::load_suite({SHADECHECK_SOURCE_DIR "/cases/seed/lighted_cube.toml"});
    return suite.cases.at(0);
  }();
  return c;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  shadecheck::PageCapture cap;
  try {
    shadecheck::parse_capture_report(text, cap);
  } catch (const std::exception&) {
    return 0;  // refused: what the harness says as a browser error
  }
  if (cap.status != shadecheck::PageStatus::drawn) return 0;
  if (cap.canvas.pixels() != cap.covered.size()) std::abort();
  const shadecheck::PageScene ps = shadecheck::page_scene(cap, *shadecheck::builtin_profile("webgl-guide"), the_case());
  if (ps.not_judged.empty()) {
    const shadecheck::ref::Mesh& m = ps.scene.mesh;
    for (const std::uint32_t i : m.indices)
      if (i >= m.positions.size() || i >= m.normals.size()) std::abort();
  }
  return 0;
}
