// The reference cache keeps exactly what the verdict is judged against: every library case's
// expected image, stored and read back, equals the one computed (value, both bands, coverage,
// undefined flags, effects); keys differ where the image does; damage is refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "shadecheck/case_file.h"
#include "shadecheck/reference_cache.h"
#include "shadecheck/runner.h"
#include "test_util.h"

namespace shadecheck {
namespace {

namespace fs = std::filesystem;

TEST(ReferenceCache, EveryLibraryCaseReadsBackExactlyAsComputed) {
  const Suite suite = load_suite({SHADECHECK_SOURCE_DIR "/cases"});
  ASSERT_GE(suite.cases.size(), 100u);
  testing::TempDir dir;
  const ReferenceCache cache{dir.str() + "/cache"};
  std::set<std::string> keys;
  ref::Expected previous;  // the case before's image, with its per-term images: lent to the next read
  for (const CaseSpec& c : suite.cases) {
    const ref::Expected ex = expected_image(c);
    const std::string key = expected_image_key(c);
    keys.insert(key);
    ASSERT_EQ(store_expected(cache, key, ex, c.scene.clear_color), "") << c.name;
    ref::Expected back;
    std::string note;
    ASSERT_TRUE(load_expected(cache, key, back, note)) << c.name << ": " << note;
    EXPECT_EQ(back.width, ex.width);
    EXPECT_EQ(back.height, ex.height);
    EXPECT_TRUE(back.value == ex.value && back.lo == ex.lo && back.hi == ex.hi && back.loose_lo == ex.loose_lo &&
                back.loose_hi == ex.loose_hi)
        << c.name;
    EXPECT_TRUE(back.coverage == ex.coverage) << c.name;
    EXPECT_TRUE(back.undefined == ex.undefined) << c.name;
    EXPECT_EQ(back.effects.describe(), ex.effects.describe()) << c.name;
    // Read into the arrays of another image (another size, stale values, arrays the entry does
    // not have): the same image, nothing of the other left
    ref::Expected lent;
    ASSERT_TRUE(load_expected(cache, key, lent, note, &previous)) << c.name << ": " << note;
    EXPECT_TRUE(lent.value == ex.value && lent.lo == ex.lo && lent.hi == ex.hi && lent.loose_lo == ex.loose_lo &&
                lent.loose_hi == ex.loose_hi && lent.coverage == ex.coverage && lent.undefined == ex.undefined &&
                lent.loose_known == ex.loose_known && lent.width == ex.width && lent.height == ex.height)
        << c.name;
    EXPECT_TRUE(lent.ambient.empty() && lent.diffuse.empty() && lent.specular.empty() && lent.fo_lo.empty()) << c.name;
    EXPECT_TRUE(previous.value.empty() && previous.ambient.empty()) << c.name;  // given up, whatever it held
    previous = ex;
  }
  // Cases whose scenes are the same share a key; the library has far more scenes than that
  EXPECT_GE(keys.size(), suite.cases.size() - 10);
  // The key follows what the image is computed from
  CaseSpec c = suite.cases.front();
  const std::string k0 = expected_image_key(c);
  c.scene.lights.front().diffuse.x += 1e-12;
  EXPECT_NE(expected_image_key(c), k0);
  c = suite.cases.front();
  c.scene.specular_gated = !c.scene.specular_gated;
  EXPECT_NE(expected_image_key(c), k0);
  EXPECT_NE(expected_image_key(suite.cases.front(), true), k0);  // mediump bands
  // A truncated entry and one that is not an entry are refused, with the reason
  const std::string path = dir.str() + "/cache/" + k0 + ".ref";
  ASSERT_TRUE(fs::exists(path));
  fs::resize_file(path, fs::file_size(path) / 2);
  ref::Expected back;
  std::string note;
  const ref::Expected before = back;
  ref::Expected spare = expected_image(suite.cases.back());
  EXPECT_FALSE(load_expected(cache, k0, back, note, &spare));
  EXPECT_NE(note.find("ignored (truncated)"), std::string::npos) << note;
  EXPECT_TRUE(back.value == before.value && back.lo == before.lo && back.coverage == before.coverage);  // untouched
  std::ofstream(path, std::ios::binary) << "not an entry";
  EXPECT_FALSE(load_expected(cache, k0, back, note));
  EXPECT_NE(note.find("not a shadecheck reference cache entry"), std::string::npos) << note;
  EXPECT_FALSE(load_expected(cache, "0123", back, note));  // none: no note
  EXPECT_EQ(note, "");
}

// A GL that snaps vertices to 4 sub-pixel bits (the browser backend) is judged against an image
// of its own: the snap changes the value, the bands and the coverage classes, and so the key
TEST(ReferenceCache, TheVertexSnapOfTheDrawingGlIsPartOfTheKeyAndOfTheImage) {
  const Suite suite = load_suite({SHADECHECK_SOURCE_DIR "/cases/seed"});
  const CaseSpec& c = suite.cases.front();
  EXPECT_EQ(expected_image_key(c), expected_image_key(c, false, 0.0));
  EXPECT_NE(expected_image_key(c), expected_image_key(c, false, 1.0 / 32.0));
  EXPECT_NE(expected_image_key(c, false, 1.0 / 32.0), expected_image_key(c, true, 1.0 / 32.0));
  const ref::Expected fine = expected_image(c), snapped = expected_image(c, false, false, 1.0 / 32.0);
  ASSERT_EQ(fine.value.size(), snapped.value.size());
  EXPECT_LT(snapped.count(ref::Coverage::full), fine.count(ref::Coverage::full));  // the wider edge margin
  std::size_t moved = 0;
  for (std::size_t i = 0; i < fine.coverage.size(); ++i)
    if (fine.coverage[i] == ref::Coverage::full && snapped.coverage[i] == ref::Coverage::full &&
        fine.value[4 * i] != snapped.value[4 * i])
      ++moved;
  EXPECT_GT(moved, 0u);  // attributes interpolated from the snapped vertices
}

// The runner's image (the loose band on demand) has a key of its own, keeps which pixels of the
// loose band are known through the cache, and is completed from it with the options it was made
// with: the full image, bit for bit. A payload whose record of known pixels has the wrong size is
// refused.
TEST(ReferenceCache, AnImageWhoseLooseBandIsMadeOnDemandReadsBackAndCompletes) {
  const Suite suite = load_suite({SHADECHECK_SOURCE_DIR "/cases/sphere/phong_directional.toml"});
  ASSERT_EQ(suite.cases.size(), 1u);
  const CaseSpec& c = suite.cases.front();
  EXPECT_NE(expected_image_key(c), expected_image_key(c, false, 0.0, true));
  testing::TempDir dir;
  const ReferenceCache cache{dir.str() + "/cache"};
  bool hit = false;
  std::string note;
  ref::Expected first = cached_expected_image(cache, c, hit, note, 0.0, false, true);
  EXPECT_FALSE(hit);
  const std::size_t n = first.coverage.size();
  ASSERT_EQ(first.loose_known.size(), n);
  // Stored before any of its loose band is computed: no loose arrays, and none read back
  EXPECT_TRUE(first.loose_lo.empty() && first.loose_hi.empty());
  {
    ref::Expected full_image = expected_image(c);  // loose arrays, per-term images: none of them survives
    ref::Expected fresh = cached_expected_image(cache, c, hit, note, 0.0, false, true, &full_image);
    ASSERT_TRUE(hit) << note;
    EXPECT_TRUE(fresh.loose_lo.empty() && fresh.value == first.value && fresh.lo == first.lo && fresh.hi == first.hi);
    EXPECT_TRUE(fresh.loose_known == first.loose_known);
    EXPECT_TRUE(fresh.ambient.empty());  // a verdict reads no per-term image
  }
  // Half the image's loose band, before it goes in the cache
  std::vector<std::uint8_t> top(n, 0);
  std::fill(top.begin(), top.begin() + static_cast<std::ptrdiff_t>(n / 2), 1);
  const std::size_t made = ref::complete_loose(c.scene, first, top);
  EXPECT_GT(made, 100u);
  ASSERT_EQ(store_expected(cache, expected_image_key(c, false, 0.0, true), first, c.scene.clear_color), "");
  ref::Expected back = cached_expected_image(cache, c, hit, note, 0.0, false, true);
  ASSERT_TRUE(hit) << note;
  EXPECT_TRUE(back.loose_known == first.loose_known);
  EXPECT_TRUE(back.loose_lo == first.loose_lo && back.loose_hi == first.loose_hi);
  EXPECT_EQ(ref::complete_loose(c.scene, back, top), 0u);  // known already
  const std::size_t rest = ref::complete_loose(c.scene, back, std::vector<std::uint8_t>(n, 1));
  EXPECT_GT(rest, 100u);
  const ref::Expected full = expected_image(c);
  EXPECT_TRUE(back.loose_lo == full.loose_lo && back.loose_hi == full.loose_hi && back.lo == full.lo &&
              back.hi == full.hi && back.value == full.value && back.undefined == full.undefined);
  // A record of known pixels one short: refused
  ref::Expected bad = first;
  bad.loose_known.pop_back();
  ref::Expected out;
  EXPECT_FALSE(expected_from_payload(expected_payload(bad, c.scene.clear_color), out));
  EXPECT_TRUE(expected_from_payload(expected_payload(first, c.scene.clear_color), out));
}

// Past its cap the folder loses its oldest entries
TEST(ReferenceCache, TheFolderKeepsToItsCap) {
  const Suite suite = load_suite({SHADECHECK_SOURCE_DIR "/cases/seed"});
  testing::TempDir dir;
  ReferenceCache cache{dir.str() + "/cache"};
  const ref::Expected ex = expected_image(suite.cases.front());
  ASSERT_EQ(store_expected(cache, "a", ex, suite.cases.front().scene.clear_color), "");
  const auto one = fs::file_size(dir.str() + "/cache/a.ref");
  cache.max_bytes = one + one / 2;
  ASSERT_EQ(store_expected(cache, "b", ex, suite.cases.front().scene.clear_color), "");
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.str() + "/cache")) ++entries;
  EXPECT_EQ(entries, 1u);
  EXPECT_TRUE(fs::exists(dir.str() + "/cache/b.ref"));
}

}  // namespace
}  // namespace shadecheck
