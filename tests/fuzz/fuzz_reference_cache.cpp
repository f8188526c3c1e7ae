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
// previous one's.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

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
  static shadecheck::ref::Expected recycled;
  shadecheck::ref::Expected ex;
  const bool leave_background = size > 0 && (data[0] & 2) != 0;
  if (shadecheck::expected_from_payload(payload, ex, &recycled, leave_background)) {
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
    recycled = std::move(ex);
  }
  return 0;
}
