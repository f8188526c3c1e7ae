#include "shadecheck/reference_cache.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/uio.h>
#include <unistd.h>

#include <fmt/format.h>
#include <xxhash.h>
#if SHADECHECK_XXH_DISPATCH
#include <xxh_x86dispatch.h>  // XXH3_64bits_withSeed and XXH3_128bits: the dispatching ones
#endif

#include "shadecheck/profile.h"
#include "shadecheck/runner.h"

namespace shadecheck {

namespace fs = std::filesystem;

const char* reference_build_hash() { return SHADECHECK_REFERENCE_HASH; }

namespace {

constexpr char kMagic[8] = {'S', 'C', 'R', 'E', 'F', '0', '0', '6'};
// An entry's first read (its head and, for most images, the payload's sizes and flags), and each
// further read of what precedes the values
constexpr std::size_t kFirstRead = std::size_t{64} << 10;

// Bytes appended field by field (never a struct's padding)
struct Bytes {
  std::string b;
  template <typename T> void put(const T& x) {
    static_assert(std::is_trivially_copyable_v<T>);
    b.append(reinterpret_cast<const char*>(&x), sizeof x);
  }
  void put3(const ref::dvec3& v) { put(v.x), put(v.y), put(v.z); }
  void put4(const ref::dvec4& v) { put(v.x), put(v.y), put(v.z), put(v.w); }
  void putm(const ref::dmat4& m) {
    for (int c = 0; c < 4; ++c) put4(m[c]);
  }
  template <typename T> void vec(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) b.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
};

// Reads n bytes at `offset` of an open file into the buffers of `v` (which it uses up), short
// reads and interruptions resumed; false where the file has fewer or cannot be read
bool read_at(int fd, std::uint64_t offset, iovec* v, int n) {
  for (; n > 0 && v->iov_len == 0; ++v) --n;  // (a read of nothing reads nothing, not an end of file)
  while (n > 0) {
    const ssize_t got = ::preadv(fd, v, n, static_cast<off_t>(offset));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    offset += static_cast<std::uint64_t>(got);
    auto left = static_cast<std::size_t>(got);
    for (; n > 0 && left >= v->iov_len; ++v, --n) left -= v->iov_len;  // (and the empty ones after them)
    if (n > 0) v->iov_base = static_cast<char*>(v->iov_base) + left, v->iov_len -= left;
  }
  return true;
}

// An entry's payload as its parser reads it: all of it in memory (`memory`; `fd` -1), or its
// first bytes in memory and the rest in the entry's file, from `offset` on, read as the parser
// wants them: the sizes and flags into `buffer`, the pixels' values straight into the image's
// planes, never through a buffer or a mapping (mapping an entry's pages cost five times the
// copy on a virtual machine, whose page tables are the hypervisor's)
struct Payload {
  std::string_view memory;
  std::size_t size = 0;
  int fd = -1;
  std::uint64_t offset = 0;
  std::string* buffer = nullptr;  // the file's first bytes; memory views it from `offset` on
  bool failed = false;            // the file could not be read (not: its contents are wrong)

  // The payload's first `end` bytes in memory (or as many as it has), read on from the file
  // with some to spare: the parser asks field by field
  std::string_view extend(std::size_t end) {
    if (fd < 0 || end <= memory.size() || memory.size() >= size) return memory;
    const std::size_t want = std::min(size, std::max(end, memory.size() + kFirstRead));
    const std::size_t from = buffer->size();
    buffer->resize(static_cast<std::size_t>(offset) + want);
    iovec v{buffer->data() + from, buffer->size() - from};
    if (!read_at(fd, from, &v, 1)) {
      failed = true;
      buffer->resize(from);
    }
    return memory = std::string_view(*buffer).substr(static_cast<std::size_t>(offset));
  }
  // Into the buffers of v, the payload's bytes from `at` on: false where it has not as many
  bool read(std::size_t at, iovec* v, int n) {
    std::size_t bytes = 0;
    for (int i = 0; i < n; ++i) bytes += v[i].iov_len;
    if (at > size || bytes > size - at) return false;
    if (at <= memory.size() && bytes <= memory.size() - at) {
      for (int i = 0; i < n; ++i) {
        std::memcpy(v[i].iov_base, memory.data() + at, v[i].iov_len);
        at += v[i].iov_len;
      }
      return true;
    }
    if (fd < 0) return false;
    failed = !read_at(fd, offset + at, v, n);
    return !failed;
  }
};

// Reads back what Bytes wrote; every read is bounds-checked, and where `src` is set, bytes past
// the end of `b` are asked of it
struct Reader {
  std::string_view b;
  std::size_t at = 0;
  bool ok = true;
  Payload* src = nullptr;
  bool has(std::size_t n) {
    const auto held = [&] { return at <= b.size() && n <= b.size() - at; };
    if (ok && !held() && src && n <= SIZE_MAX - at) b = src->extend(at + n);
    return ok = ok && held();
  }
  template <typename T> T get() {
    T x{};
    if (!has(sizeof x)) return x;
    std::memcpy(&x, b.data() + at, sizeof x);
    at += sizeof x;
    return x;
  }
  template <typename T> void vec(std::vector<T>& v, std::uint64_t limit) {
    const auto n = get<std::uint64_t>();
    if (!ok || n > limit || !has(static_cast<std::size_t>(n) * sizeof(T))) {
      ok = false;
      return;
    }
    v.resize(static_cast<std::size_t>(n));
    if (n) std::memcpy(v.data(), b.data() + at, static_cast<std::size_t>(n) * sizeof(T));
    at += static_cast<std::size_t>(n) * sizeof(T);
  }
};

constexpr std::uint64_t kBasis = 1469598103934665603ull, kPrime = 1099511628211ull;

// A checksum of bytes: xxHash's XXH3 (on the x86 build of the library, through its dispatch to
// the widest vectors the CPU has: 2.5 times the word-wise FNV-1a this was, which made two fifths
// of a warm read; the same value on every CPU)
std::uint64_t checksum(const char* p, std::size_t n, std::uint64_t seed = 0) { return XXH3_64bits_withSeed(p, n, seed); }

// An entry's checksum: the checksums of its payload's pieces, in order, folded into one. The
// pieces: what comes before the pixels' values, each run's values in each plane, what follows
// them. The thread that copies a run's values into an image hashes them while they are in its
// cache: the payload is read once.
struct Fold {
  std::uint64_t r = kBasis;
  void add(std::uint64_t h) { r = (r ^ h) * kPrime; }
};

ref::Plane ref::Expected::*const kPlanes[5] = {&ref::Expected::value, &ref::Expected::lo, &ref::Expected::hi,
                                               &ref::Expected::loose_lo, &ref::Expected::loose_hi};
// The planes stored for a pixel: all five, or where the image has no loose arrays yet or its
// loose band is still to be computed there (the image's loose_known), the first three
std::size_t planes_at(bool loose_arrays, const std::vector<std::uint8_t>& loose_known, std::size_t i) {
  return loose_arrays && (loose_known.empty() || loose_known[i]) ? 5 : 3;
}

// A run of pixels of one kind, as the payload holds it: its length times four, plus the kind
enum RunKind : std::uint32_t {
  kBackground = 0,  // the clear colour, bands collapsed onto it
  kFive = 1,        // explicit: value, tight and loose band stored
  kThree = 2,       // explicit: value and tight band; the loose band is still to be computed there
};
// Runs are at most this long where they are stored (a read shares an image's runs among its
// threads whole), any length up to the image's where they are read
constexpr std::size_t kMaxRun = 4096;

// The payload keeps what the verdict needs (value, both bands, coverage, undefined flags, which
// pixels' loose band is known, the effects; not the per-term images, which grading computes for
// itself, nor the first-order bounds of the benchmark): the image as runs of background and
// explicit pixels, then the explicit pixels' values plane by plane (value, tight band, then the
// loose band of those whose loose band is known), so that a read copies each plane's run whole.
std::string payload_of(const ref::Expected& ex, const ref::dvec4& clear, std::uint64_t* sum = nullptr) {
  Bytes o;
  const std::size_t px = static_cast<std::size_t>(ex.width) * static_cast<std::size_t>(ex.height);
  o.put(static_cast<std::int32_t>(ex.width)), o.put(static_cast<std::int32_t>(ex.height)), o.put4(clear);
  std::vector<std::uint8_t> cov(px);
  const bool loose_arrays = ex.loose_lo.size() == ex.value.size();
  std::vector<std::uint32_t> runs;
  std::vector<std::size_t> starts;
  // Pixels a read left unwritten are background (of coverage none, holding the clear colour)
  if (!ex.unwritten_background.empty() && ex.background != clear)
    throw std::logic_error("reference cache: an image's unwritten background is not the clear colour it is stored with");
  std::vector<std::uint8_t> unwritten(ex.unwritten_background.empty() ? 0 : px, 0);
  for (const auto& [from, to] : ex.unwritten_background)
    std::fill(unwritten.begin() + static_cast<std::ptrdiff_t>(from), unwritten.begin() + static_cast<std::ptrdiff_t>(to), 1);
  for (std::size_t i = 0; i < px; ++i) {
    cov[i] = static_cast<std::uint8_t>(ex.coverage[i]);
    bool background = ex.coverage[i] == ref::Coverage::none;
    if (unwritten.empty() || !unwritten[i])
      for (std::size_t c = 0; c < 4 && background; ++c)
        for (std::size_t p = 0; p < (loose_arrays ? 5u : 3u); ++p)
          background = background && (ex.*kPlanes[p])[4 * i + c] == clear[static_cast<int>(c)];
    const RunKind k = background ? kBackground : planes_at(loose_arrays, ex.loose_known, i) == 5 ? kFive : kThree;
    if (i == 0 || k != (runs.back() & 3) || runs.back() >> 2 == kMaxRun) runs.push_back(k), starts.push_back(i);
    runs.back() += 4;
  }
  o.vec(cov);
  o.vec(ex.undefined);
  o.vec(ex.loose_known);
  o.put(static_cast<std::uint8_t>(loose_arrays));
  o.vec(runs);
  Fold fold;
  fold.add(checksum(o.b.data(), o.b.size()));
  for (std::size_t p = 0; p < (loose_arrays ? 5u : 3u); ++p) {
    const ref::Plane& plane = ex.*kPlanes[p];
    for (std::size_t k = 0; k < runs.size(); ++k) {
      if ((runs[k] & 3) == kBackground || ((runs[k] & 3) == kThree && p >= 3)) continue;
      const std::size_t at = o.b.size(), bytes = 4 * sizeof(double) * (runs[k] >> 2);
      o.b.append(reinterpret_cast<const char*>(plane.data() + 4 * starts[k]), bytes);
      fold.add(checksum(o.b.data() + at, bytes));
    }
  }
  const std::size_t tail = o.b.size();
  o.put(ex.effects.mask), o.put(static_cast<std::int32_t>(ex.effects.light_count));
  o.put(static_cast<std::uint8_t>(ex.effects.infinite_viewer)), o.put(static_cast<std::uint8_t>(ex.effects.specular_ungated));
  o.put(static_cast<std::uint8_t>(ex.effects.per_light_attenuation));
  fold.add(checksum(o.b.data() + tail, o.b.size() - tail));
  if (sum) *sum = fold.r;
  return o.b;
}

// Whether any of the bytes is above `most` (one pass the compiler vectorises)
bool any_above(const std::uint8_t* p, std::size_t n, std::uint8_t most) {
  std::uint8_t above = 0;
  for (std::size_t i = 0; i < n; ++i) above |= static_cast<std::uint8_t>(p[i] > most);
  return above != 0;
}

// Bytes of one plane's values read at once (and then hashed, while the cache holds them), and
// runs read by one call at most
constexpr std::size_t kBatchBytes = std::size_t{256} << 10;
constexpr int kBatchRuns = 512;

// Into `ex`, a fresh image, or one whose arrays came from a recycled one: every element of every
// array kept is written below (the background's, with `leave_background`, recorded as unwritten
// instead), and the arrays the payload does not hold are emptied. `sum`: the entry's checksum of
// the payload, where it parses.
bool expected_of(Payload& src, ref::Expected& ex, bool leave_background, std::uint64_t& sum) {
  Reader r{src.memory, 0, true, &src};
  ex.width = r.get<std::int32_t>(), ex.height = r.get<std::int32_t>();
  ref::dvec4 clear;
  clear.x = r.get<double>(), clear.y = r.get<double>(), clear.z = r.get<double>(), clear.w = r.get<double>();
  if (!r.ok || ex.width <= 0 || ex.height <= 0 || ex.width > 8192 || ex.height > 8192) return false;
  const std::size_t px = static_cast<std::size_t>(ex.width) * static_cast<std::size_t>(ex.height);
  std::vector<std::uint8_t> cov;
  r.vec(cov, px);
  r.vec(ex.undefined, px);
  r.vec(ex.loose_known, px);
  const auto arrays_flag = r.get<std::uint8_t>();
  const bool loose_arrays = arrays_flag == 1;
  std::vector<std::uint32_t> stored_runs;
  r.vec(stored_runs, px);
  if (!r.ok || cov.size() != px || arrays_flag > 1 || (!ex.loose_known.empty() && ex.loose_known.size() != px) ||
      (!loose_arrays && ex.loose_known.empty()) || any_above(cov.data(), px, 2) ||
      any_above(ex.loose_known.data(), ex.loose_known.size(), 1))
    return false;
  // The runs, each with how many explicit pixels, and how many of them with five planes, come
  // before it in the payload; a run's kind must agree with the pixels' record of a known loose band
  struct Run {
    std::size_t from, to;
    RunKind kind;
    std::size_t explicit_before, five_before;
  };
  std::vector<Run> runs;
  runs.reserve(stored_runs.size() + 1);
  std::size_t at = 0, n_explicit = 0, n_five = 0;
  for (const std::uint32_t word : stored_runs) {
    const std::size_t n = word >> 2;
    const auto kind = static_cast<RunKind>(word & 3);
    if (n == 0 || n > px - at || kind > kThree) return false;
    if (kind == kBackground && any_above(cov.data() + at, n, 0)) return false;  // covered: not background
    if (kind != kBackground) {
      const std::uint8_t* known = ex.loose_known.data() + (ex.loose_known.empty() ? 0 : at);
      const bool five = loose_arrays && (ex.loose_known.empty() || std::find(known, known + n, 0) == known + n);
      const bool three = !loose_arrays || (!ex.loose_known.empty() && !any_above(known, n, 0));
      if (kind == kFive ? !five : !three) return false;
    }
    runs.push_back({at, at + n, kind, n_explicit, n_five});
    at += n;
    n_explicit += kind != kBackground ? n : 0;
    n_five += kind == kFive ? n : 0;
  }
  // The values, then the effects (11 bytes): the payload's end
  constexpr std::size_t kTail = 4 + 4 + 3;
  const std::size_t doubles = 4 * (3 * n_explicit + 2 * n_five);
  if (at != px || r.at > src.size || doubles * sizeof(double) + kTail != src.size - r.at) return false;
  Fold fold;
  fold.add(checksum(r.b.data(), r.at));
  // Without loose arrays (every loose band still to be computed), three planes
  const std::size_t n_planes = loose_arrays ? 5 : 3;
  double* planes[5] = {};
  for (std::size_t p = 0; p < n_planes; ++p) {
    (ex.*kPlanes[p]).resize(4 * px);
    planes[p] = (ex.*kPlanes[p]).data();
  }
  for (std::size_t p = n_planes; p < 5; ++p) (ex.*kPlanes[p]).clear();
  ex.coverage.resize(px);
  std::memcpy(ex.coverage.data(), cov.data(), px);
  // Where each plane's values begin in the payload
  constexpr std::size_t kPixel = 4 * sizeof(double);
  std::size_t section[5];
  for (std::size_t p = 0; p < 5; ++p) section[p] = r.at + kPixel * (p < 3 ? p * n_explicit : 3 * n_explicit + (p - 3) * n_five);
  const double background[4] = {clear.x, clear.y, clear.z, clear.w};
  ex.unwritten_background.clear();
  if (leave_background) {
    ex.background = clear;
    for (const Run& run : runs)
      if (run.kind == kBackground) ex.unwritten_background.emplace_back(run.from, run.to);
  }
  // Every plane, one after another, run by run: a run's values read from the payload
  // (consecutive runs at once, straight into the plane, then hashed while the cache holds them),
  // or the clear colour (or nothing, where the background is left); a loose band still to be
  // computed is the tight, copied from the plane it is in. One thread: the copy is the kernel's,
  // as fast on one core as memory lets it be (two threads, one started per read, cost a suite's
  // warm run more than they gained).
  std::vector<iovec> batch;
  std::vector<std::size_t> batch_runs;
  std::size_t batch_at = 0, batch_bytes = 0;
  const auto flush = [&](std::size_t p) {
    if (batch.empty()) return true;
    if (!src.read(batch_at, batch.data(), static_cast<int>(batch.size()))) return false;
    for (const std::size_t k : batch_runs)
      fold.add(checksum(reinterpret_cast<const char*>(planes[p] + 4 * runs[k].from), kPixel * (runs[k].to - runs[k].from)));
    batch.clear(), batch_runs.clear();
    batch_bytes = 0;
    return true;
  };
  for (std::size_t p = 0; p < n_planes; ++p) {
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const Run& run = runs[k];
      double* to = planes[p] + 4 * run.from;
      const std::size_t n = run.to - run.from;
      if (run.kind == kBackground) {
        if (!leave_background)
          for (std::size_t j = 0; j < n; ++j) std::memcpy(to + 4 * j, background, sizeof background);
      } else if (run.kind == kThree && p >= 3) {
        std::memcpy(to, planes[p - 2] + 4 * run.from, kPixel * n);
      } else {
        // A plane's runs lie one after another in its section
        if (batch.empty()) batch_at = section[p] + kPixel * (p < 3 ? run.explicit_before : run.five_before);
        batch.push_back({to, kPixel * n});
        batch_runs.push_back(k);
        batch_bytes += kPixel * n;
        if ((batch_bytes >= kBatchBytes || batch.size() == kBatchRuns) && !flush(p)) return false;
      }
    }
    if (!flush(p)) return false;
  }
  char tail_bytes[kTail];
  iovec tail_v{tail_bytes, kTail};
  if (!src.read(src.size - kTail, &tail_v, 1)) return false;
  Reader tail{std::string_view(tail_bytes, kTail)};
  ex.effects.mask = tail.get<std::uint32_t>();
  ex.effects.light_count = tail.get<std::int32_t>();
  ex.effects.infinite_viewer = tail.get<std::uint8_t>() != 0;
  ex.effects.specular_ungated = tail.get<std::uint8_t>() != 0;
  ex.effects.per_light_attenuation = tail.get<std::uint8_t>() != 0;
  if (!tail.ok || (!ex.undefined.empty() && ex.undefined.size() != px)) return false;
  fold.add(checksum(tail_bytes, kTail));
  sum = fold.r;
  return true;
}

// The payload parsed into `out` (as expected_from_payload), and its checksum
bool parse_payload(Payload& payload, ref::Expected& out, ref::Expected* recycle, bool leave_background, std::uint64_t& sum) {
  ref::Expected ex;
  if (recycle) {
    // The arrays the payload fills, with their memory; the rest of the image stays fresh
    for (ref::Plane ref::Expected::*plane : kPlanes) (ex.*plane).swap((*recycle).*plane);
    ex.coverage.swap(recycle->coverage);
    ex.undefined.swap(recycle->undefined);
    ex.loose_known.swap(recycle->loose_known);
    *recycle = ref::Expected{};
  }
  if (!expected_of(payload, ex, leave_background, sum)) return false;
  out = std::move(ex);
  return true;
}

// The payload of `size` bytes at `offset` of an open file parsed into `out` (as parse_payload),
// `head` holding the file's bytes up to some point past `offset`: the rest is read as the parser
// wants it. `failed`: the file could not be read.
bool parse_file_payload(int fd, std::string& head, std::uint64_t offset, std::size_t size, ref::Expected& out,
                        ref::Expected* recycle, bool leave_background, std::uint64_t& sum, bool& failed) {
  Payload in{std::string_view(head).substr(static_cast<std::size_t>(offset)), size, fd, offset, &head};
  in.memory = in.memory.substr(0, size);
  const bool ok = parse_payload(in, out, recycle, leave_background, sum);
  failed = in.failed;
  return ok;
}

}  // namespace

std::string expected_payload(const ref::Expected& ex, const ref::dvec4& clear) { return payload_of(ex, clear); }
bool expected_from_payload(std::string_view payload, ref::Expected& out, ref::Expected* recycle, bool leave_background) {
  std::uint64_t sum = 0;
  Payload in{payload, payload.size()};
  return parse_payload(in, out, recycle, leave_background, sum);
}
bool expected_from_file(int fd, std::uint64_t offset, std::size_t size, std::size_t in_memory, ref::Expected& out,
                        ref::Expected* recycle, bool leave_background) {
  std::string head(static_cast<std::size_t>(offset) + std::min(in_memory, size), '\0');
  iovec v{head.data(), head.size()};
  std::uint64_t sum = 0;
  bool failed = false;
  return read_at(fd, 0, &v, 1) && parse_file_payload(fd, head, offset, size, out, recycle, leave_background, sum, failed);
}

namespace {

fs::path entry_path(const ReferenceCache& cache, const std::string& key) { return fs::path(cache.dir) / (key + ".ref"); }

// An open file, closed when it goes
struct OpenFile {
  int fd;
  explicit OpenFile(const fs::path& path) : fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC)) {}
  OpenFile(const OpenFile&) = delete;
  OpenFile& operator=(const OpenFile&) = delete;
  ~OpenFile() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string expected_image_key(const CaseSpec& c, bool mediump_shader, double vertex_snap_px, bool loose_on_demand) {
  const ref::Scene& s = c.scene;
  Bytes k;
  k.b = std::string("shadecheck reference ") + reference_build_hash() + '\0';
  const ref::RasterOptions o = reference_options(c, mediump_shader, false, vertex_snap_px);
  k.put(static_cast<std::uint8_t>(o.eye_space));
  k.put(o.edge_margin_px), k.put(o.vertex_snap_px);
  k.put(static_cast<std::uint8_t>(o.precision == ref::Precision::mediump ? 1 : 0));
  k.put(static_cast<std::uint8_t>(loose_on_demand));
  // The mesh's arrays whole (their elements are their doubles, unpadded: the bytes put3 and put4
  // would append one by one)
  static_assert(sizeof(ref::dvec3) == 3 * sizeof(double) && sizeof(ref::dvec4) == 4 * sizeof(double));
  k.b.reserve(k.b.size() + 1024 +
              (s.mesh.positions.size() + s.mesh.normals.size()) * sizeof(ref::dvec3) +
              s.mesh.colors.size() * sizeof(ref::dvec4) + s.mesh.indices.size() * sizeof(s.mesh.indices[0]));
  k.vec(s.mesh.positions);
  k.vec(s.mesh.normals);
  k.vec(s.mesh.colors);
  k.vec(s.mesh.indices);
  k.putm(s.model);
  k.putm(s.camera.view), k.putm(s.camera.projection), k.put3(s.camera.eye);
  k.put(static_cast<std::uint8_t>(s.camera.orthographic)), k.put(static_cast<std::uint8_t>(s.camera.infinite_viewer));
  k.put(static_cast<std::uint64_t>(s.lights.size()));
  for (const ref::Light& l : s.lights) {
    k.put(static_cast<std::uint8_t>(l.kind)), k.put3(l.direction), k.put3(l.position), k.put3(l.ambient), k.put3(l.diffuse);
    k.put3(l.specular), k.put(static_cast<std::uint8_t>(l.attenuation.enabled)), k.put(l.attenuation.a), k.put(l.attenuation.b);
    k.put(l.attenuation.c);
  }
  const ref::Material& m = s.material;
  k.put(static_cast<std::uint8_t>(m.base_from_vertex)), k.put3(m.ka), k.put3(m.kd), k.put3(m.ks), k.put(m.shininess), k.put(m.alpha);
  k.put3(s.global_ambient);
  k.put(static_cast<std::uint8_t>(s.attenuation.enabled)), k.put(s.attenuation.a), k.put(s.attenuation.b), k.put(s.attenuation.c);
  k.put(static_cast<std::uint8_t>(s.specular_model)), k.put(static_cast<std::uint8_t>(s.specular_gated));
  k.put(static_cast<std::uint8_t>(s.frequency)), k.put(static_cast<std::uint8_t>(s.two_sided)), k.put(static_cast<std::uint8_t>(s.cull));
  k.put(static_cast<std::int32_t>(s.width)), k.put(static_cast<std::int32_t>(s.height)), k.put4(s.clear_color);
  // 128 bits of XXH3 (the key holds the whole mesh: megabytes)
  const XXH128_hash_t h = XXH3_128bits(k.b.data(), k.b.size());
  return fmt::format("{:016x}{:016x}", h.high64, h.low64);
}

bool load_expected(const ReferenceCache& cache, const std::string& key, ref::Expected& out, std::string& note,
                   ref::Expected* recycle, bool leave_background) {
  note.clear();
  if (cache.dir.empty()) return false;
  const fs::path path = entry_path(cache, key);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  const auto ignored = [&](const std::string& why) {
    note = fmt::format("reference cache entry {} ignored ({}); the expected image is computed again", path.string(), why);
    return false;
  };
  const OpenFile in(path);
  struct stat st {};
  if (in.fd < 0 || ::fstat(in.fd, &st) != 0 || st.st_size < 0 || st.st_size > (off_t{1} << 34))
    return ignored("it cannot be read");
  const auto length = static_cast<std::size_t>(st.st_size);
  // Read, not mapped: the head and what the payload holds before the pixels' values into memory,
  // the values straight into the image's planes (Payload). Entries are replaced by a rename and
  // trimmed by unlinking, never cut in place, so the open entry does not change under the read.
  std::string head(std::min(length, kFirstRead), '\0');
  iovec v{head.data(), head.size()};
  if (!read_at(in.fd, 0, &v, 1)) return ignored("it cannot be read");
  if (head.size() < sizeof kMagic || std::memcmp(head.data(), kMagic, sizeof kMagic) != 0)
    return ignored("not a shadecheck reference cache entry");
  Reader r{head};
  r.at = sizeof kMagic;
  const auto key_len = r.get<std::uint32_t>();
  if (!r.ok || key_len != key.size() || r.at + key_len > head.size() || head.compare(r.at, key_len, key) != 0)
    return ignored("its key is another's");
  r.at += key_len;
  const auto size = r.get<std::uint64_t>(), sum = r.get<std::uint64_t>();
  if (!r.ok || size != length - r.at) return ignored("truncated");
  // Parsed (which checks every size and bound itself, so a corrupt payload parses into nothing
  // worse than a wrong image) and hashed as it is read; the image is kept only if the checksum
  // matches
  std::uint64_t got = 0;
  bool failed = false;
  ref::Expected parsed;
  if (!parse_file_payload(in.fd, head, r.at, static_cast<std::size_t>(size), parsed, recycle, leave_background, got, failed))
    return ignored(failed ? "it cannot be read" : "its contents are malformed");
  if (got != sum) return ignored("its checksum does not match");
  out = std::move(parsed);
  return true;
}

std::string store_expected(const ReferenceCache& cache, const std::string& key, const ref::Expected& ex,
                           const ref::dvec4& clear) {
  if (cache.dir.empty()) return {};
  std::error_code ec;
  fs::create_directories(cache.dir, ec);
  std::uint64_t sum = 0;
  const std::string payload = payload_of(ex, clear, &sum);
  Bytes head;
  head.b.append(kMagic, sizeof kMagic);
  head.put(static_cast<std::uint32_t>(key.size()));
  head.b += key;
  head.put(static_cast<std::uint64_t>(payload.size())), head.put(sum);
  const fs::path path = entry_path(cache, key);
  const fs::path tmp = path.string() + fmt::format(".tmp{}", static_cast<long>(getpid()));
  {
    std::ofstream o(tmp, std::ios::binary);
    o << head.b << payload;
    if (!o) {
      fs::remove(tmp, ec);
      return "reference cache: cannot write " + tmp.string();
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return "reference cache: cannot write " + path.string();
  }
  // The cap: oldest entries out first
  std::vector<std::pair<fs::file_time_type, fs::path>> entries;
  std::uint64_t total = 0;
  for (const auto& e : fs::directory_iterator(cache.dir, ec)) {
    if (!e.is_regular_file(ec) || e.path().extension() != ".ref") continue;
    total += e.file_size(ec);
    entries.emplace_back(e.last_write_time(ec), e.path());
  }
  std::sort(entries.begin(), entries.end());
  for (const auto& [t, p] : entries) {
    if (total <= cache.max_bytes) break;
    const auto size = fs::file_size(p, ec);
    if (fs::remove(p, ec)) total -= std::min<std::uint64_t>(total, size);
  }
  return {};
}

ref::Expected cached_expected_image(const ReferenceCache& cache, const CaseSpec& c, bool& hit, std::string& note,
                                    double vertex_snap_px, bool mediump_shader, bool loose_on_demand,
                                    ref::Expected* recycle, bool leave_background) {
  hit = false;
  note.clear();
  if (cache.dir.empty()) return expected_image(c, mediump_shader, false, vertex_snap_px, loose_on_demand);
  const std::string key = expected_image_key(c, mediump_shader, vertex_snap_px, loose_on_demand);
  ref::Expected ex;
  if (load_expected(cache, key, ex, note, recycle, leave_background)) {
    hit = true;
    // What complete_loose renders the rest with (the payload holds pixels, not options)
    ex.options = reference_options(c, mediump_shader, false, vertex_snap_px, loose_on_demand);
    return ex;
  }
  ex = expected_image(c, mediump_shader, false, vertex_snap_px, loose_on_demand);
  const std::string why = store_expected(cache, key, ex, c.scene.clear_color);
  if (!why.empty()) note += (note.empty() ? "" : "; ") + why;
  return ex;
}

}  // namespace shadecheck
