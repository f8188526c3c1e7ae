// The case x mistake sensitivity matrix: computed from the catalogue's images and each case's
// bands, every claim of the library borne out, and docs/case-matrix.md keeping the matrix.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "shadecheck/case_file.h"
#include "shadecheck/errors.h"
#include "shadecheck/sensitivity.h"
#include "test_util.h"

namespace shadecheck {
namespace {

namespace fs = std::filesystem;
const std::string kSource = SHADECHECK_SOURCE_DIR;

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every case's `detects`, `blind_to`, effects and description against the matrix; the matrix in
// the docs as computed; and the gaps it was built to close, closed
TEST(Sensitivity, EveryClaimOfTheLibraryIsBorneOutAndTheDocsKeepTheMatrix) {
  const Suite suite = load_suite({kSource + "/cases"});
  const std::vector<CaseSensitivity> rows = suite_sensitivity(suite);
  ASSERT_EQ(rows.size(), suite.cases.size());
  for (std::size_t k = 0; k < rows.size(); ++k)
    for (const std::string& why : unshown_claims(suite.cases[k], rows[k])) ADD_FAILURE() << suite.cases[k].file << ": " << why;
  const std::string doc = read_file(kSource + "/docs/case-matrix.md");
  const auto at = doc.find("| case | 1 |");
  ASSERT_NE(at, std::string::npos) << "docs/case-matrix.md has no sensitivity matrix";
  EXPECT_EQ(doc.substr(at), sensitivity_markdown(rows))
      << "regenerate the matrix in docs/case-matrix.md with: shadecheck cases cases --sensitivity";
  // A mistake that changes some case's image is detected by some case, save those that only
  // draw inside every band they change
  const auto detected_by = [&](ref::Mistake m) {
    return std::count_if(rows.begin(), rows.end(), [&](const CaseSensitivity& r) { return r.detects(m); });
  };
  for (ref::Mistake m : ref::all_mistakes()) EXPECT_GT(detected_by(m), 0) << ref::mistake_name(m) << " is detected by no case";
  // The gaps: a model-matrix mistake and a normal transformed as a point, for each light
  // kind and frequency of Lambert
  const auto row = [&](const std::string& name) -> const CaseSensitivity& {
    const auto it = std::find_if(rows.begin(), rows.end(), [&](const CaseSensitivity& r) { return r.case_name == name; });
    EXPECT_NE(it, rows.end()) << name;
    return *it;
  };
  for (const char* name : {"cube.skewed_scale_directional", "sphere.skewed_directional_per_fragment",
                           "torus.skewed_point_per_vertex", "sphere.skewed_scale_point"})
    for (ref::Mistake m : {ref::Mistake::model_matrix_for_normals, ref::Mistake::normal_as_point,
                           ref::Mistake::normal_not_transformed})
      EXPECT_TRUE(row(name).detects(m)) << name << " " << ref::mistake_name(m);
  EXPECT_TRUE(row("cube.nonuniform_scale_per_fragment").detects(ref::Mistake::model_matrix_for_normals));
}

// A claim the matrix does not show is reported, naming the case and the mistake; so is a
// blindness that is not one
TEST(Sensitivity, AClaimNotBorneOutIsReported) {
  testing::TempDir dir;
  const std::string base = read_file(kSource + "/cases/seed/lighted_cube.toml");
  const auto write_case = [&](const std::string& extra) {
    std::string text = base;
    const std::string head = "name = \"seed.lighted_cube\"\n";
    text.replace(text.find(head), head.size(), head + extra);
    // its shaders, found beside the case
    fs::create_directories(fs::path(dir.str()) / "shaders");
    for (const char* f : {"lighted_cube.vert", "lighted_cube.frag"})
      fs::copy_file(kSource + "/cases/seed/shaders/" + f, fs::path(dir.str()) / "shaders" / f, fs::copy_options::overwrite_existing);
    std::ofstream(fs::path(dir.str()) / "case.toml") << text;
    return load_suite({(fs::path(dir.str()) / "case.toml").string()});
  };
  // An identity model matrix cannot tell the model matrix from the normal matrix
  Suite s = write_case("detects = [\"model_matrix_for_normals\", \"light_negated\"]\n");
  ASSERT_EQ(s.cases.size(), 1u);
  CaseSensitivity row = case_sensitivity(s.cases[0]);
  std::vector<std::string> claims = unshown_claims(s.cases[0], row);
  ASSERT_EQ(claims.size(), 1u);
  EXPECT_NE(claims[0].find("seed.lighted_cube: its 'detects' key claims it detects model_matrix_for_normals"), std::string::npos)
      << claims[0];
  EXPECT_TRUE(row.detects(ref::Mistake::light_negated));
  // Blind to what it shows: said wrongly
  s = write_case("blind_to = [\"light_negated\"]\nblind_why = \"not so\"\n");
  row = case_sensitivity(s.cases[0]);
  claims = unshown_claims(s.cases[0], row);
  ASSERT_EQ(claims.size(), 1u);
  EXPECT_NE(claims[0].find("its 'blind_to' key says it cannot show light_negated, but it does"), std::string::npos) << claims[0];
  // An unknown name, and a blindness without its why: input errors with their lines
  try {
    write_case("detects = [\"model_matrix\"]\n");
    ADD_FAILURE() << "an unknown mistake name was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("case.toml:7: 'detects' entries are names of the mistake catalogue"), std::string::npos)
        << e.what();
  }
  try {
    write_case("blind_to = [\"no_ambient\"]\n");
    ADD_FAILURE() << "blind_to without blind_why was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'blind_to' needs 'blind_why'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace shadecheck
