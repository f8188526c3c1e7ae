// A page's capture read as a scene and held to a case (page_scene.h), without a browser: the
// capture reports are written here as the capture script writes them (tests/data/pages/
// capture-seeds), then edited as a page could make them.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "shadecheck/browser.h"
#include "shadecheck/case_file.h"
#include "shadecheck/page_scene.h"
#include "shadecheck/profile.h"

namespace {

using shadecheck::PageCapture;
using shadecheck::PageScene;
using nlohmann::json;

const std::string kSource = SHADECHECK_SOURCE_DIR;

json seed(const std::string& name) {
  std::ifstream in(kSource + "/tests/data/pages/capture-seeds/" + name + ".json");
  std::stringstream ss;
  ss << in.rdbuf();
  return json::parse(ss.str());
}
const shadecheck::CaseSpec& lighted_cube() {
  static const shadecheck::CaseSpec c = shadecheck::load_suite({kSource + "/cases/seed/lighted_cube.toml"}).cases.at(0);
  return c;
}
PageScene read(const json& report, const char* profile = "webgl-guide") {
  PageCapture cap;
  shadecheck::parse_capture_report(report.dump(), cap);
  EXPECT_EQ(cap.status, shadecheck::PageStatus::drawn);
  return shadecheck::page_scene(cap, *shadecheck::builtin_profile(profile), lighted_cube());
}
std::string all(const PageScene& ps) {
  std::string out;
  for (const std::string& f : ps.findings) out += f + "\n";
  return out;
}

TEST(PageScene, EachQuantityThatDiffersFromTheCaseIsNamedAndTheSceneIsWhatThePageAskedFor) {
  const PageScene ps = read(seed("elements"));
  const std::string f = all(ps);
  EXPECT_NE(f.find("u_LightDirection is (0.5, 3, 4): not normalised"), std::string::npos) << f;
  EXPECT_NE(f.find("u_MvpMatrix"), std::string::npos) << f;  // the identity, not the case's camera
  EXPECT_NE(f.find("the page draws 1 triangles"), std::string::npos) << f;
  EXPECT_EQ(f.find("u_LightColor"), std::string::npos) << "white, as the case's: " << f;
  EXPECT_EQ(ps.not_judged, "");
  // The drawing's scene is the page's: its triangle, its light as given (not normalised)
  ASSERT_EQ(ps.scene.mesh.indices.size(), 3u);
  ASSERT_EQ(ps.scene.lights.size(), 1u);
  EXPECT_DOUBLE_EQ(ps.scene.lights[0].direction.y, 3.0);
  EXPECT_EQ(ps.scene.width, 2);
}

TEST(PageScene, AnAttributeThatReadsPastItsBufferIsNotJudgedAndSaysWhy) {
  json r = seed("elements");
  r["draws"][0]["attributes"][0]["stride"] = 64;  // a_Position, 3 vertices of 12 bytes each
  const PageScene ps = read(r);
  EXPECT_NE(ps.not_judged.find("a_Position reads past the end of its buffer"), std::string::npos) << ps.not_judged;
  r = seed("elements");
  r["draws"][0]["count"] = 300;  // more indices than the index buffer holds
  EXPECT_NE(read(r).not_judged.find("past the index buffer"), std::string::npos);
  // drawArrays' count and first are the page's alone: a trillion vertices, or indices past 2^32,
  // are not walked one by one
  for (const auto& [first, count] : {std::pair<double, double>{0, 1e12}, {4294967290.0, 10}, {-1, 3}}) {
    r = seed("arrays");
    r["draws"][0]["first"] = first;
    r["draws"][0]["count"] = count;
    EXPECT_NE(read(r).not_judged.find("gl.drawArrays draws"), std::string::npos) << first << " " << count;
  }
}

TEST(PageScene, AReportThatCannotBeTheScriptsIsRefused) {
  json r = seed("elements");
  r["pixels"] = "AAAA";  // not a 2 x 2 canvas
  PageCapture cap;
  EXPECT_THROW(shadecheck::parse_capture_report(r.dump(), cap), std::exception);
  EXPECT_THROW(shadecheck::parse_capture_report("{\"status\": \"drawn\"", cap), std::exception);
  // The page chooses every number: one no integer of its field holds is refused by name, never
  // converted (51e21 as an index type was undefined behaviour, found by fuzz_page_capture)
  for (const auto& [key, value] : std::vector<std::pair<std::string, json>>{
           {"indexType", 51e21}, {"mode", -1}, {"count", 1e300}, {"first", 0.5}, {"elementBuffer", 4294967296.0}}) {
    r = seed("elements");
    r["draws"][0][key] = value;
    try {
      shadecheck::parse_capture_report(r.dump(), cap);
      ADD_FAILURE() << key << " = " << value.dump() << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
  // and an integral double in range is its integer
  r = seed("elements");
  r["draws"][0]["count"] = 3.0;
  EXPECT_NO_THROW(shadecheck::parse_capture_report(r.dump(), cap));
  EXPECT_EQ(cap.draws.at(0).count, 3);
}

TEST(PageScene, AnElementOfAPerLightArrayIsHeldToThatLightOfTheCase) {
  json r = seed("elements");
  auto& u = r["draws"][0]["uniforms"];
  u = json::array({{{"name", "u_LightDiffuse[0]"}, {"type", 35665}, {"value", {1, 1, 1}}},
                   {{"name", "u_LightDiffuse[1]"}, {"type", 35665}, {"value", {0, 0, 0}}}});  // past the case's one light: dark
  EXPECT_EQ(all(read(r, "native")), std::string("the page draws 1 triangles (of some area); the assignment's cube has 12\n"));
  u[0]["value"] = {1, 0.5, 1};
  const std::string f = all(read(r, "native"));
  EXPECT_NE(f.find("u_LightDiffuse[0]"), std::string::npos) << f;
  EXPECT_EQ(f.find("u_LightDiffuse[1]"), std::string::npos) << f;
}

}  // namespace
