// The reference cache keeps exactly what the verdict is judged against: every library case's
// expected image, stored and read back, equals the one computed (value, both bands, coverage,
// undefined flags, effects); keys differ where the image does; damage is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include <fmt/format.h>

#include <fcntl.h>
#include <unistd.h>

#include "shadecheck/case_file.h"
#include "shadecheck/compare.h"
#include "shadecheck/report.h"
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
  std::ofstream(path, std::ios::binary) << "SC";  // shorter than the magic
  EXPECT_FALSE(load_expected(cache, k0, back, note));
  EXPECT_NE(note.find("not a shadecheck reference cache entry"), std::string::npos) << note;
  EXPECT_FALSE(load_expected(cache, "0123", back, note));  // none: no note
  EXPECT_EQ(note, "");
}

// What a verdict is made of, every number to the last bit
std::string outcome(const CompareResult& m) {
  char buf[320];
  std::snprintf(buf, sizeof buf, "%s max %.17g at %d,%d,%d band use %.17g outside %zu/%zu width %.17g extra %zu missing %zu: %s",
                verdict_name(m.verdict), m.max_error, m.worst.x, m.worst.y, m.worst.channel, m.max_band_use, m.over_fail,
                m.over_warn, m.mean_band_width, m.extra, m.missing, m.reason.c_str());
  return buf;
}

// The runner reads entries leaving the background unwritten (two thirds of a typical image's
// pixels): for every library case, the runs it records are exactly the pixels of the image that
// hold the clear colour and no surface, every other pixel is the image's, a comparison reads the
// same verdict, worst pixel and band use from it as from the full image (with a drawing that
// misses pixels, covers background and strays from the band), it stores the same entry, and
// once write_background has run it is the full image, whatever the recycled arrays held. Until
// then, no image of it is written.
TEST(ReferenceCache, AReadThatLeavesTheBackgroundComparesAsTheFullImageAndIsWrittenOnDemand) {
  const Suite suite = load_suite({SHADECHECK_SOURCE_DIR "/cases"});
  testing::TempDir dir;
  const ReferenceCache cache{dir.str() + "/cache"};
  ref::Expected stale;
  std::size_t left_total = 0, pixels_total = 0;
  for (const CaseSpec& c : suite.cases) {
    const ref::Expected ex = expected_image(c);
    const std::string key = expected_image_key(c);
    ASSERT_EQ(store_expected(cache, key, ex, c.scene.clear_color), "") << c.name;
    // The arrays lent: the last case's planes, every value of them made absurd
    for (ref::Plane* p : {&stale.value, &stale.lo, &stale.hi, &stale.loose_lo, &stale.loose_hi}) p->assign(p->size(), -7.25);
    ref::Expected left;
    std::string note;
    ASSERT_TRUE(load_expected(cache, key, left, note, &stale, true)) << c.name << ": " << note;
    const std::size_t n = ex.coverage.size();
    std::vector<std::uint8_t> is_background(n, 0);
    for (const auto& [from, to] : left.unwritten_background) {
      ASSERT_LE(from, to);
      ASSERT_LE(to, n);
      for (std::size_t i = from; i < to; ++i) is_background[i] = 1;
    }
    EXPECT_EQ(left.background, c.scene.clear_color) << c.name;
    std::size_t left_px = 0;
    for (std::size_t i = 0; i < n; ++i) {
      bool background = ex.coverage[i] == ref::Coverage::none;
      for (const ref::Plane* p : {&ex.value, &ex.lo, &ex.hi, &ex.loose_lo, &ex.loose_hi})
        for (std::size_t ch = 0; ch < 4; ++ch) background = background && (*p)[4 * i + ch] == c.scene.clear_color[static_cast<int>(ch)];
      ASSERT_EQ(is_background[i] != 0, background) << c.name << " pixel " << i;
      left_px += is_background[i];
      if (background) continue;
      for (std::size_t k = 4 * i; k < 4 * i + 4; ++k)
        ASSERT_TRUE(left.value[k] == ex.value[k] && left.lo[k] == ex.lo[k] && left.hi[k] == ex.hi[k] &&
                    left.loose_lo[k] == ex.loose_lo[k] && left.loose_hi[k] == ex.loose_hi[k])
            << c.name << " pixel " << i;
    }
    left_total += left_px;
    pixels_total += n;
    // A drawing of the value, a channel of every fifth covered pixel pushed off it, every
    // eleventh covered pixel missed, every thirteenth background pixel covered
    Image act(ex.width, ex.height);
    std::vector<std::uint8_t> covered(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 4 * i; k < 4 * i + 4; ++k) act.rgba[k] = static_cast<float>(ex.value[k]);
      const bool surface = ex.coverage[i] != ref::Coverage::none;
      covered[i] = surface ? i % 11 != 0 : i % 13 == 0;
      if (surface && i % 5 == 0) act.rgba[4 * i + i % 3] += 3e-3f;
    }
    for (const Target t : {Target::rgba32f, Target::rgba8})
      EXPECT_EQ(outcome(compare(left, act, covered, t, c.tolerance(t))), outcome(compare(ex, act, covered, t, c.tolerance(t))))
          << c.name << " " << target_name(t);
    EXPECT_EQ(expected_payload(left, c.scene.clear_color), expected_payload(ex, c.scene.clear_color)) << c.name;
    // No image of it is written before its background is
    if (c.name == suite.cases.front().name) {
      EXPECT_THROW((void)write_case_images(dir.str() + "/images", left, act, compare(left, act, covered, Target::rgba32f,
                                                                                      c.tolerance(Target::rgba32f)),
                                           Target::rgba32f, c.tolerance(Target::rgba32f)),
                   std::logic_error);
    }
    ref::write_background(left);
    EXPECT_TRUE(left.unwritten_background.empty());
    EXPECT_TRUE(left.value == ex.value && left.lo == ex.lo && left.hi == ex.hi && left.loose_lo == ex.loose_lo &&
                left.loose_hi == ex.loose_hi && left.coverage == ex.coverage)
        << c.name;
    stale = std::move(left);
  }
  // The library's images are mostly background: what the read leaves is most of their pixels
  EXPECT_GT(left_total, pixels_total / 2);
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
  // (computed, it leaves its background unwritten, as the runner's image does; compared whole below)
  EXPECT_FALSE(first.unwritten_background.empty());
  ref::write_background(first);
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

// The arrays a read fills, byte for byte (a damaged value may be a NaN, which == would call
// unequal); the background is compared only where both wrote it
bool same_bytes(const ref::Expected& a, const ref::Expected& b) {
  const auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof x[0]) == 0);
  };
  return a.width == b.width && a.height == b.height && same(a.value, b.value) && same(a.lo, b.lo) && same(a.hi, b.hi) &&
         same(a.loose_lo, b.loose_lo) && same(a.loose_hi, b.loose_hi) && same(a.coverage, b.coverage) &&
         same(a.undefined, b.undefined) && same(a.loose_known, b.loose_known) &&
         a.effects.describe() == b.effects.describe();
}

// An open file holding `bytes`, closed and removed when it goes
struct FileOf {
  std::string path;
  int fd;
  FileOf(const std::string& p, const std::string& bytes) : path(p) {
    std::ofstream(path, std::ios::binary) << bytes;
    fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  }
  FileOf(const FileOf&) = delete;
  FileOf& operator=(const FileOf&) = delete;
  ~FileOf() {
    ::close(fd);
    std::remove(path.c_str());
  }
};

// load_expected reads an entry's first bytes at once and the rest as the parser wants them, the
// values straight into the planes: whatever it holds at once (none of the payload, part of the
// sizes, all of them, part of the values, all), the image is the one the payload gives from
// memory, bit for bit, the background left or written; a file shorter than it says, or one that
// cannot be read, gives no image. And a byte damaged anywhere in an entry is refused with a note,
// the image it was to go into untouched; in the pixels' values, by the checksum.
TEST(ReferenceCache, AnEntryReadFromItsFileIsItsPayloadAndNoDamagedByteOfItIsTrusted) {
  testing::TempDir dir;
  Suite suite = load_suite({SHADECHECK_SOURCE_DIR "/cases/sphere/phong_directional.toml"});
  ASSERT_EQ(suite.cases.size(), 1u);
  CaseSpec other = suite.cases.front();
  other.scene.width = other.scene.height = 100;
  const ref::Expected stale = expected_image(other);  // arrays of another size, per-term images
  for (const int size : {256, 20}) {  // the library's size, and one whose entry is read whole at once
    CaseSpec c = suite.cases.front();
    c.scene.width = c.scene.height = size;
    // The runner's image with the loose band made at every third pixel: runs of background,
    // of five planes and of three
    ref::Expected ex = expected_image(c, false, false, 0.0, true);
    std::vector<std::uint8_t> want(ex.coverage.size(), 0);
    for (std::size_t i = 0; i < want.size(); i += 3) want[i] = 1;
    ASSERT_GT(ref::complete_loose(c.scene, ex, want), 0u);
    const std::string payload = expected_payload(ex, c.scene.clear_color);
    for (const bool leave : {false, true}) {
      ref::Expected from_memory;
      ASSERT_TRUE(expected_from_payload(payload, from_memory, nullptr, leave));
      EXPECT_EQ(from_memory.unwritten_background.empty(), !leave);
      const auto unwritten = from_memory.unwritten_background;
      ref::write_background(from_memory);
      ref::Expected lent = stale;  // each read into the arrays of the one before, as the runner reads
      for (const std::size_t pad : {0u, 29u}) {
        const FileOf file(dir.str() + "/payload", std::string(pad, 'x') + payload);
        ASSERT_GE(file.fd, 0);
        for (const std::size_t in_memory : {std::size_t{0}, std::size_t{1}, std::size_t{60}, std::size_t{3000},
                                            payload.size() / 2, payload.size() - 5, payload.size(), payload.size() + 9}) {
          ref::Expected from_file;
          ASSERT_TRUE(expected_from_file(file.fd, pad, payload.size(), in_memory, from_file, &lent, leave))
              << size << " " << in_memory;
          EXPECT_TRUE(from_file.unwritten_background == unwritten) << size << " " << pad << " " << in_memory;
          ref::write_background(from_file);
          EXPECT_TRUE(same_bytes(from_file, from_memory)) << size << " " << pad << " " << in_memory << " " << leave;
          lent = std::move(from_file);
        }
        // Told it is longer than it is, or shorter: no image
        ref::Expected none;
        EXPECT_FALSE(expected_from_file(file.fd, pad, payload.size() + 8, 100, none));
        EXPECT_FALSE(expected_from_file(file.fd, pad, payload.size() - 8, 100, none));
        EXPECT_TRUE(none.value.empty() && none.width == 0);
      }
    }
    // A file cut short under the read (the values past the first bytes are not there), and one
    // that cannot be read at all
    {
      const FileOf file(dir.str() + "/cut", payload.substr(0, payload.size() * 3 / 4));
      ref::Expected none;
      EXPECT_FALSE(expected_from_file(file.fd, 0, payload.size(), 100, none));
      EXPECT_TRUE(none.value.empty() && none.width == 0);
      const int write_only = ::open(file.path.c_str(), O_WRONLY | O_CLOEXEC);
      ASSERT_GE(write_only, 0);
      EXPECT_FALSE(expected_from_file(write_only, 0, payload.size(), 100, none));
      ::close(write_only);
    }
    // Damage, one byte at a time, all over a stored entry
    const ReferenceCache cache{dir.str() + "/cache"};
    const std::string key = expected_image_key(c, false, 0.0, true);
    ASSERT_EQ(store_expected(cache, key, ex, c.scene.clear_color), "");
    const std::string path = dir.str() + "/cache/" + key + ".ref";
    std::string entry(fs::file_size(path), '\0');
    std::ifstream(path, std::ios::binary).read(entry.data(), static_cast<std::streamsize>(entry.size()));
    ASSERT_EQ(entry.size(), payload.size() + 8 + 4 + key.size() + 16);
    std::size_t by_checksum = 0;
    for (std::size_t k = 0; k <= 60; ++k) {
      const std::size_t at = k == 60 ? entry.size() - 1 : k * entry.size() / 60;
      std::string damaged = entry;
      damaged[at] = static_cast<char>(damaged[at] ^ 0x10);
      std::ofstream(path, std::ios::binary) << damaged;
      ref::Expected out;
      out.width = 7;
      std::string note;
      EXPECT_FALSE(load_expected(cache, key, out, note, nullptr, k % 2 == 0)) << size << " byte " << at;
      EXPECT_NE(note.find("ignored ("), std::string::npos) << note;
      EXPECT_TRUE(out.width == 7 && out.value.empty()) << size << " byte " << at;
      by_checksum += note.find("its checksum does not match") != std::string::npos;
      // The second half of a large entry is pixels' values, which only the checksum can judge
      if (size == 256 && at > entry.size() / 2 && at < entry.size() - 11) {
        EXPECT_NE(note.find("its checksum does not match"), std::string::npos) << "byte " << at << ": " << note;
      }
    }
    EXPECT_GT(by_checksum, 0u);
    std::ofstream(path, std::ios::binary) << entry;  // sound again: read
    ref::Expected back;
    std::string note;
    ASSERT_TRUE(load_expected(cache, key, back, note)) << note;
    ref::Expected from_memory;
    ASSERT_TRUE(expected_from_payload(payload, from_memory));
    EXPECT_TRUE(same_bytes(back, from_memory));
  }
}

// Past its cap the folder loses its oldest entries
// A run reads the next case's entry on a thread of its own while the current case's runs draw
// (run_jobs): a second run of the sphere's and the cube's cases and mutants, in this process
// (each case's entry read ahead of it), and then with one entry in the middle damaged and
// another missing, gets every verdict, worst pixel, band use and drawn image of the first; the
// second run takes every case's image from the cache, the third all but those two, which are
// computed again (and the damaged one's read ahead of its case refused).
TEST(ReferenceCache, ReadsAheadOfTheirCaseGiveTheImagesTheRunsWouldHaveRead) {
  testing::TempDir dir;
  RunOptions opt;
  opt.paths = {SHADECHECK_SOURCE_DIR "/cases/sphere", SHADECHECK_SOURCE_DIR "/cases/cube", SHADECHECK_SOURCE_DIR "/cases/mutants"};
  opt.case_timeout = 0.0;  // in this process: one run_jobs over every job
  opt.reference_cache.dir = dir.str() + "/cache";
  const RunReport first = run_suite(opt);
  ASSERT_GE(first.results.size(), 60u);
  const auto outcome = [](const CaseResult& r) {
    return fmt::format("{} {} {:.17g} {},{},{} {:.17g} {}", r.id, verdict_name(r.verdict), r.cmp.max_error, r.cmp.worst.x,
                       r.cmp.worst.y, r.cmp.worst.channel, r.cmp.max_band_use, r.image_hash);
  };
  const auto cached = [](const RunReport& rep) {
    std::set<std::string> cases, from_cache;
    for (const CaseResult& r : rep.results) {
      cases.insert(r.case_name);
      if (r.reference_cached) from_cache.insert(r.case_name);
    }
    return std::make_pair(cases.size(), from_cache.size());
  };
  EXPECT_EQ(cached(first).second, 0u);
  const RunReport second = run_suite(opt);
  ASSERT_EQ(second.results.size(), first.results.size());
  for (std::size_t i = 0; i < first.results.size(); ++i) EXPECT_EQ(outcome(second.results[i]), outcome(first.results[i]));
  const auto [cases, from_cache] = cached(second);
  EXPECT_GE(cases, 25u);
  EXPECT_EQ(from_cache, cases);
  // One entry damaged (a byte of its values flipped), another gone
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(dir.str() + "/cache")) entries.push_back(e.path());
  std::sort(entries.begin(), entries.end());
  ASSERT_GE(entries.size(), 10u);
  std::string bytes(fs::file_size(entries[3]), '\0');
  std::ifstream(entries[3], std::ios::binary).read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x5a);
  std::ofstream(entries[3], std::ios::binary | std::ios::trunc) << bytes;
  fs::remove(entries[7]);
  const RunReport third = run_suite(opt);
  ASSERT_EQ(third.results.size(), first.results.size());
  for (std::size_t i = 0; i < first.results.size(); ++i) EXPECT_EQ(outcome(third.results[i]), outcome(first.results[i]));
  EXPECT_EQ(cached(third).second, cases - 2);
}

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
