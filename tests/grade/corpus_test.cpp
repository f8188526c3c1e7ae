// The grading corpus (tests/data/corpus, written by make_corpus.py there): submissions in both
// textbook conventions, per vertex and per fragment, directional and point lights, each correct
// or with one typical mistake, graded with the ready assignments of assignments/. Every correct
// one gets full marks, every wrong one loses points, at least 90% are named correctly (the
// mistake in every set of names a failing case gives) and none is misnamed (a failing case that
// names mistakes, none of them the one made). The figures are printed.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <set>

#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "test_util.h"

namespace {

using shadecheck::testing::Outcome;
using shadecheck::testing::read;
using shadecheck::testing::shadecheck;
using shadecheck::testing::TempDir;
namespace fs = std::filesystem;

const std::string kSource = SHADECHECK_SOURCE_DIR;

TEST(Corpus, CorrectOnesFullMarksWrongOnesLosePointsAndTheMistakeIsNamed) {
  TempDir dir;
  int good = 0, good_full = 0, wrong = 0, wrong_lost = 0, named = 0, misnamed = 0;
  std::vector<fs::path> assignments;
  for (const auto& e : fs::directory_iterator(kSource + "/tests/data/corpus"))
    if (e.is_directory()) assignments.push_back(e.path());
  std::sort(assignments.begin(), assignments.end());
  ASSERT_GE(assignments.size(), 8u);
  std::set<std::string> mistakes_made;
  for (const fs::path& corpus : assignments) {
    const std::string a = corpus.filename().string();
    const std::string out = dir.str() + "/" + a;
    const Outcome r = shadecheck("grade --assignment '" + kSource + "/assignments/" + a + ".toml' '" + corpus.string() +
                                 "' --out '" + out + "'");
    ASSERT_EQ(r.rc, 0) << a << "\n" << r.out;
    // A ready assignment leaves no catalogued mistake undetectable
    EXPECT_EQ(r.out.find("warning:"), std::string::npos) << a << "\n" << r.out;
    for (const auto& s : fs::directory_iterator(corpus)) {
      const std::string sub = s.path().filename().string();
      const nlohmann::json g = nlohmann::json::parse(read(out + "/" + sub + "/grade.json"));
      EXPECT_EQ(g["schema"], "shadecheck.grade");
      EXPECT_EQ(g["schema_version"], 1);
      const double score = g["score"].get<double>(), max = g["max_score"].get<double>();
      if (sub.rfind("good_", 0) == 0) {
        ++good;
        good_full += score == max;
        EXPECT_EQ(score, max) << a << "/" << sub << ": a correct submission lost points\n" << g.dump(2);
        continue;
      }
      ASSERT_EQ(sub.rfind("wrong_", 0), 0u) << sub;
      const std::string made = sub.substr(6, sub.find("__") == std::string::npos ? std::string::npos : sub.find("__") - 6);
      mistakes_made.insert(made);
      ++wrong;
      wrong_lost += score < max;
      EXPECT_LT(score, max) << a << "/" << sub << ": a wrong submission got full marks";
      bool is_named = false, is_misnamed = false;
      for (const auto& c : g["cases"]) {
        if (c["points"].get<double>() >= c["max_points"].get<double>() || c["mistake_names"].empty()) continue;
        const auto& names = c["mistake_names"];
        const bool has = std::find(names.begin(), names.end(), made) != names.end();
        is_named = is_named || has;
        is_misnamed = is_misnamed || !has;
        EXPECT_TRUE(has) << a << "/" << sub << " misnamed on " << c["name"] << ": " << names.dump();
      }
      named += is_named && !is_misnamed;
      misnamed += is_misnamed;
      EXPECT_TRUE(is_named) << a << "/" << sub << ": the mistake is not named";
    }
  }
  std::cout << "Corpus: " << good + wrong << " submissions over " << assignments.size() << " assignments; correct " << good_full
            << " of " << good << " full marks; wrong " << wrong_lost << " of " << wrong << " lose points; named correctly "
            << named << " of " << wrong << " (" << (wrong ? 100 * named / wrong : 0) << "%), misnamed " << misnamed << "; "
            << mistakes_made.size() << " kinds of mistake\n";
  EXPECT_GE(good + wrong, 60);
  EXPECT_EQ(good_full, good);
  EXPECT_EQ(wrong_lost, wrong);
  EXPECT_GE(named, 0.9 * wrong);
  EXPECT_EQ(misnamed, 0);
  // Every mistake the issue lists is in the corpus
  for (const char* m : {"normal_not_normalised", "model_matrix_for_normals", "normal_not_transformed", "normal_as_point",
                        "ambient_without_base", "diffuse_without_base", "half_lambert", "point_light_as_direction",
                        "position_not_transformed", "light_not_normalised", "light_vector_per_vertex", "specular_tinted",
                        "linear_distance_term", "directional_as_point", "half_vector_from_unnormalised", "base_colour_ignored"})
    EXPECT_TRUE(mistakes_made.count(m)) << m << " is in no submission of the corpus";
}

}  // namespace
