// Baselines and flakes on a run report: what is a regression, an unexpected pass, a flake.
#include "shadecheck/baseline.h"

#include <gtest/gtest.h>

#include "shadecheck/errors.h"
#include "test_util.h"

namespace {

using shadecheck::Verdict;

shadecheck::RunReport report_of(std::vector<std::pair<std::string, Verdict>> runs) {
  shadecheck::RunReport rep;
  for (const auto& [id, v] : runs) {
    shadecheck::CaseResult r;
    r.id = id;
    r.case_name = id.substr(0, id.find('['));
    r.verdict = v;
    rep.results.push_back(r);
  }
  return rep;
}

TEST(Baseline, NamesRegressionsUnexpectedPassesAndFlakes) {
  const auto rep = report_of({{"a[rgba8]", Verdict::fail},          // expected pass: regression
                              {"b[rgba8]", Verdict::pass},          // expected fail: unexpected pass
                              {"c[rgba8]", Verdict::fail},          // expected fail: as expected
                              {"d[rgba8]", Verdict::crash},         // expected fail: its failing status changed
                              {"e[rgba8]", Verdict::fail},          // failed, passed on the rerun: a flake
                              {"f[rgba8]", Verdict::timeout},       // a known flake (pattern)
                              {"g[rgba8]", Verdict::warn},          // passing: fine
                              {"h[rgba8]", Verdict::undefined_only}});
  const std::map<std::string, std::string> base = {
      {"b[rgba8]", "fail"}, {"c[rgba8]", "fail"}, {"d[rgba8]", "fail"}, {"gone[rgba8]", "fail"}};
  const auto o = shadecheck::compare_to_baseline(rep, base, {"f*"}, {"e[rgba8]"});
  EXPECT_EQ(o.regressions, (std::vector<std::string>{"a[rgba8]: expected pass, now fail", "d[rgba8]: expected fail, now crash",
                                                     "gone[rgba8]: expected fail, now missing"}));
  EXPECT_EQ(o.unexpected_passes, std::vector<std::string>{"b[rgba8]: expected fail, now pass"});
  EXPECT_EQ(o.flakes, (std::vector<std::string>{"e[rgba8]: fail, then passed on the rerun", "f[rgba8]: timeout (a known flake)"}));
  EXPECT_EQ(o.flake_ids, (std::vector<std::string>{"e[rgba8]", "f[rgba8]"}));
  EXPECT_FALSE(o.ok());
  // All as the baseline says: ok
  const auto same = shadecheck::compare_to_baseline(report_of({{"c[rgba8]", Verdict::fail}, {"g[rgba8]", Verdict::pass}}),
                                                    {{"c[rgba8]", "fail"}}, {}, {});
  EXPECT_TRUE(same.ok());
  EXPECT_TRUE(same.flakes.empty());
}

TEST(Baseline, FilesNameTheirBadLines) {
  shadecheck::testing::TempDir dir;
  const auto b = shadecheck::load_baseline(dir.write("b.csv", "# comment\n\na[rgba8],FAIL  # trailing\n"));
  EXPECT_EQ(b.at("a[rgba8]"), "fail");
  try {
    shadecheck::load_baseline(dir.write("bad.csv", "a[rgba8],fail\nno comma here\n"));
    FAIL() << "accepted";
  } catch (const shadecheck::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:2: expected 'id,status'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(shadecheck::load_baseline(dir.str() + "/none.csv"), shadecheck::InputError);
}

}  // namespace
