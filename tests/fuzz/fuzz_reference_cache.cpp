// libFuzzer target: the reference cache's entry parser (reference_cache.h), on damaged payloads.
// Random bytes would never pass an entry's checksum, so the input is read as edits of a sound
// payload (a small library case's expected image: the full one, or the runner's with its loose
// band computed at half the pixels, by the first byte's parity): a length to cut it to, then
// (offset, byte) pairs written over it. A payload the parser accepts must be a usable image:
// every plane and flag array the size of the image, the loose arrays absent only where the
// record of known pixels says some are still to be computed, and (read as the runner reads, the
// background left unwritten: the first byte's second bit) the runs left in order, inside the
// image and of pixels no surface covers, which a comparison never reads. Each is read into the
// arrays of the image accepted before it, as the runner reads one case's image into the
// previous one's. The same payload is also written into a file, after some bytes of another
// entry's head, and read as load_expected reads entries (its first bytes at once, the rest as the
// parser wants them, the values straight into the planes; how many at once: the second byte):
// that read must accept exactly what the one from memory accepts, into the same image, bit for bit.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>

#include <unistd.h>

#include "shadecheck/case_file.h"
#include "shadecheck/reference_cache.h"
#include "shadecheck/runner.h"

namespace {
const std::string& sound_payload(bool lazy) {
  static const std::array<std::string, 2> p = [] {
    shadecheck::Suite suite = shadecheck::load_suite({SHADECHECK_SOURCE_DIR "/cases/sphere/coarse_per_vertex.toml"});
    shadecheck::CaseSpec& c = suite.cases.at(0);
    c.scene.width = c.scene.height = 24;  // small: the parser, not the reference, is under test
    shadecheck::ref::Expected half = shadecheck::expected_image(c, false, false, 0.0, true);
    std::vector<std::uint8_t> want(half.coverage.size(), 0);
    for (std::size_t i = 0; i < want.size(); i += 2) want[i] = 1;
    shadecheck::ref::complete_loose(c.scene, half, want);
    return std::array<std::string, 2>{shadecheck::expected_payload(shadecheck::expected_image(c), c.scene.clear_color),
                                      shadecheck::expected_payload(half, c.scene.clear_color)};
  }();
  return p[lazy ? 1 : 0];
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string payload = sound_payload(size > 0 && (data[0] & 1) != 0);
  std::size_t at = 0;
  if (size >= 4) {  // the length to keep, as a fraction of the payload's
    const std::uint32_t cut = static_cast<std::uint32_t>(data[0]) | static_cast<std::uint32_t>(data[1]) << 8 |
                              static_cast<std::uint32_t>(data[2]) << 16 | static_cast<std::uint32_t>(data[3]) << 24;
    if (cut % 4 == 0) payload.resize(static_cast<std::size_t>(cut / 4) % (payload.size() + 1));
    at = 4;
  }
  for (; at + 3 <= size && !payload.empty(); at += 3) {
    const std::size_t off = (static_cast<std::size_t>(data[at]) | static_cast<std::size_t>(data[at + 1]) << 8) * 7 % payload.size();
    payload[off] = static_cast<char>(data[at + 2]);
  }
  // Read, as the runner does, into the arrays of the image read before (another size, stale values)
  static shadecheck::ref::Expected recycled, recycled_file;
  shadecheck::ref::Expected ex, from_file;
  const bool leave_background = size > 0 && (data[0] & 2) != 0;
  const bool accepted = shadecheck::expected_from_payload(payload, ex, &recycled, leave_background);
  // The same bytes from a file, behind a head of `pad` bytes
  static const int fd = [] {
    char name[] = "/tmp/fuzz_reference_cache_XXXXXX";
    const int f = mkstemp(name);
    if (f < 0) __builtin_trap();
    unlink(name);
    return f;
  }();
  const std::size_t pad = size > 4 ? data[4] % 61 : 13;
  const std::string file = std::string(pad, 'h') + payload;
  if (ftruncate(fd, 0) != 0 || pwrite(fd, file.data(), file.size(), 0) != static_cast<ssize_t>(file.size())) __builtin_trap();
  const std::size_t in_memory = size > 1 ? static_cast<std::size_t>(data[1]) * 211 : 0;
  if (shadecheck::expected_from_file(fd, pad, payload.size(), in_memory, from_file, &recycled_file, leave_background) != accepted)
    __builtin_trap();
  if (accepted) {
    const std::size_t px = static_cast<std::size_t>(ex.width) * static_cast<std::size_t>(ex.height);
    const bool loose_arrays = ex.loose_lo.size() == 4 * px && ex.loose_hi.size() == 4 * px;
    const bool loose_left = ex.loose_lo.empty() && ex.loose_hi.empty() && ex.loose_known.size() == px;
    if (ex.value.size() != 4 * px || ex.lo.size() != 4 * px || ex.hi.size() != 4 * px || !(loose_arrays || loose_left) ||
        (!ex.loose_known.empty() && ex.loose_known.size() != px) || ex.coverage.size() != px ||
        (!ex.undefined.empty() && ex.undefined.size() != px))
      __builtin_trap();
    for (const shadecheck::ref::Coverage c : ex.coverage)
      if (static_cast<int>(c) > 2) __builtin_trap();
    if (!leave_background && !ex.unwritten_background.empty()) __builtin_trap();
    std::size_t end = 0;
    for (const auto& [from, to] : ex.unwritten_background) {
      if (from < end || to <= from || to > px) __builtin_trap();
      for (std::size_t i = from; i < to; ++i)
        if (ex.coverage[i] != shadecheck::ref::Coverage::none) __builtin_trap();
      end = to;
    }
    shadecheck::ref::write_background(ex);
    shadecheck::ref::write_background(from_file);
    const auto same = [](const auto& a, const auto& b) {
      return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof a[0]) == 0);
    };
    if (from_file.width != ex.width || from_file.height != ex.height || !same(from_file.value, ex.value) ||
        !same(from_file.lo, ex.lo) || !same(from_file.hi, ex.hi) || !same(from_file.loose_lo, ex.loose_lo) ||
        !same(from_file.loose_hi, ex.loose_hi) || !same(from_file.coverage, ex.coverage) ||
        !same(from_file.undefined, ex.undefined) || !same(from_file.loose_known, ex.loose_known) ||
        from_file.unwritten_background != ex.unwritten_background || from_file.effects.describe() != ex.effects.describe())
      __builtin_trap();
    recycled = std::move(ex);
    recycled_file = std::move(from_file);
  }
  return 0;
}
