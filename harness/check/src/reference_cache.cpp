#include "shadecheck/reference_cache.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string_view>
#include <system_error>
#include <thread>
#include <vector>

#include <unistd.h>

#include <fmt/format.h>

#include "shadecheck/profile.h"
#include "shadecheck/runner.h"

namespace shadecheck {

namespace fs = std::filesystem;

const char* reference_build_hash() { return SHADECHECK_REFERENCE_HASH; }

namespace {

constexpr char kMagic[8] = {'S', 'C', 'R', 'E', 'F', '0', '0', '4'};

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

// Reads back what Bytes wrote; every read is bounds-checked
struct Reader {
  std::string_view b;
  std::size_t at = 0;
  bool ok = true;
  template <typename T> T get() {
    T x{};
    if (at + sizeof x > b.size()) {
      ok = false;
      return x;
    }
    std::memcpy(&x, b.data() + at, sizeof x);
    at += sizeof x;
    return x;
  }
  template <typename T> void vec(std::vector<T>& v, std::uint64_t limit) {
    const auto n = get<std::uint64_t>();
    if (!ok || n > limit || at + n * sizeof(T) > b.size()) {
      ok = false;
      return;
    }
    v.resize(static_cast<std::size_t>(n));
    if (n) std::memcpy(v.data(), b.data() + at, static_cast<std::size_t>(n) * sizeof(T));
    at += static_cast<std::size_t>(n) * sizeof(T);
  }
};

// The entry's checksum: FNV-1a over 64-bit words in four interleaved lanes (one multiply's
// latency per four words, not per word: a warm run reads some 400 MB of entries), then the tail,
// then the lanes folded into one
std::uint64_t checksum(const char* p, std::size_t n, std::uint64_t seed = 0) {
  constexpr std::uint64_t kBasis = 1469598103934665603ull, kPrime = 1099511628211ull;
  std::uint64_t h[4] = {kBasis ^ seed, kBasis ^ 1, kBasis ^ 2, kBasis ^ 3};
  std::size_t i = 0;
  for (; i + 32 <= n; i += 32) {
    for (std::size_t k = 0; k < 4; ++k) {
      std::uint64_t w;
      std::memcpy(&w, p + i + 8 * k, 8);
      h[k] = (h[k] ^ w) * kPrime;
    }
  }
  for (; i < n; ++i) h[0] = (h[0] ^ static_cast<unsigned char>(p[i])) * kPrime;
  std::uint64_t r = kBasis;
  for (const std::uint64_t x : h) r = (r ^ x) * kPrime;
  return r;
}

// Runs f on a thread of its own while g runs on this one, and returns when both have (both on
// this one where no thread can be had); what g throws is thrown once f is done
template <typename F, typename G> void beside(F&& f, G&& g) {
  std::thread t;
  try {
    t = std::thread(std::ref(f));
  } catch (const std::system_error&) {
    f();
    g();
    return;
  }
  try {
    g();
  } catch (...) {
    t.join();
    throw;
  }
  t.join();
}

// Images from this many pixels up are read from an entry on two threads
constexpr std::size_t kSplitPixels = 16384;
// What a pixel holds: value, tight band, loose band (RGBA each)
constexpr std::size_t kPerPixel = 20;
ref::Plane ref::Expected::*const kPlanes[5] = {&ref::Expected::value, &ref::Expected::lo, &ref::Expected::hi,
                                               &ref::Expected::loose_lo, &ref::Expected::loose_hi};
// The planes stored for a pixel: all five, or where the image has no loose arrays yet or its
// loose band is still to be computed there (the image's loose_known), the first three
std::size_t planes_at(bool loose_arrays, const std::vector<std::uint8_t>& loose_known, std::size_t i) {
  return loose_arrays && (loose_known.empty() || loose_known[i]) ? 5 : 3;
}

// The payload keeps what the verdict needs (value, both bands, coverage, undefined flags, which
// pixels' loose band is known, the effects; not the per-term images, which grading computes for
// itself, nor the first-order bounds of the benchmark): every pixel that differs from the
// background (the clear colour, bands collapsed onto it) explicitly, the others by a bit.
std::string payload_of(const ref::Expected& ex, const ref::dvec4& clear) {
  Bytes o;
  const std::size_t px = static_cast<std::size_t>(ex.width) * static_cast<std::size_t>(ex.height);
  o.put(static_cast<std::int32_t>(ex.width)), o.put(static_cast<std::int32_t>(ex.height)), o.put4(clear);
  std::vector<std::uint8_t> explicit_px(px, 0), cov(px);
  std::size_t n_explicit = 0;
  const bool loose_arrays = ex.loose_lo.size() == ex.value.size();
  for (std::size_t i = 0; i < px; ++i) {
    cov[i] = static_cast<std::uint8_t>(ex.coverage[i]);
    bool background = ex.coverage[i] == ref::Coverage::none;
    for (std::size_t c = 0; c < 4 && background; ++c)
      for (std::size_t p = 0; p < (loose_arrays ? 5u : 3u); ++p)
        background = background && (ex.*kPlanes[p])[4 * i + c] == clear[static_cast<int>(c)];
    explicit_px[i] = background ? 0 : 1;
    n_explicit += explicit_px[i];
  }
  o.vec(cov);
  o.vec(ex.undefined);
  o.vec(explicit_px);
  o.vec(ex.loose_known);
  o.put(static_cast<std::uint8_t>(loose_arrays));
  o.put(static_cast<std::uint64_t>(n_explicit));
  std::size_t doubles = 0;
  for (std::size_t i = 0; i < px; ++i)
    if (explicit_px[i]) doubles += 4 * planes_at(loose_arrays, ex.loose_known, i);
  const std::size_t at = o.b.size();
  o.b.resize(at + doubles * sizeof(double));
  char* d = o.b.data() + at;
  for (std::size_t i = 0; i < px; ++i) {
    if (!explicit_px[i]) continue;
    const std::size_t planes = planes_at(loose_arrays, ex.loose_known, i);
    double tmp[kPerPixel];
    for (std::size_t p = 0; p < planes; ++p)
      for (std::size_t c = 0; c < 4; ++c) tmp[4 * p + c] = (ex.*kPlanes[p])[4 * i + c];
    std::memcpy(d, tmp, 4 * planes * sizeof(double));
    d += 4 * planes * sizeof(double);
  }
  o.put(ex.effects.mask), o.put(static_cast<std::int32_t>(ex.effects.light_count));
  o.put(static_cast<std::uint8_t>(ex.effects.infinite_viewer)), o.put(static_cast<std::uint8_t>(ex.effects.specular_ungated));
  o.put(static_cast<std::uint8_t>(ex.effects.per_light_attenuation));
  return o.b;
}

// Into `ex`, a fresh image, or one whose arrays came from a recycled one: every element of every
// array kept is written below, and the arrays the payload does not hold are emptied
bool expected_of(std::string_view payload, ref::Expected& ex) {
  Reader r{payload};
  ex.width = r.get<std::int32_t>(), ex.height = r.get<std::int32_t>();
  ref::dvec4 clear;
  clear.x = r.get<double>(), clear.y = r.get<double>(), clear.z = r.get<double>(), clear.w = r.get<double>();
  if (!r.ok || ex.width <= 0 || ex.height <= 0 || ex.width > 8192 || ex.height > 8192) return false;
  const std::size_t px = static_cast<std::size_t>(ex.width) * static_cast<std::size_t>(ex.height);
  std::vector<std::uint8_t> cov, explicit_px;
  r.vec(cov, px);
  r.vec(ex.undefined, px);
  r.vec(explicit_px, px);
  r.vec(ex.loose_known, px);
  const auto arrays_flag = r.get<std::uint8_t>();
  const bool loose_arrays = arrays_flag == 1;
  const auto n_explicit = r.get<std::uint64_t>();
  if (!r.ok || cov.size() != px || explicit_px.size() != px || n_explicit > px || arrays_flag > 1 ||
      (!ex.loose_known.empty() && ex.loose_known.size() != px) || (!loose_arrays && ex.loose_known.empty()))
    return false;
  // The pixels are written in two halves on two threads (writing the planes is most of a warm
  // run's reference time: 10 MiB for a 256x256 image); where the second half's values begin in
  // the payload is counted on the way
  const std::size_t half = px >= kSplitPixels ? px / 2 : px;
  std::size_t doubles = 0, counted = 0, doubles_before_half = 0;
  for (std::size_t i = 0; i < px; ++i) {
    if (i == half) doubles_before_half = doubles;
    if (explicit_px[i] > 1 || (!ex.loose_known.empty() && ex.loose_known[i] > 1)) return false;
    if (explicit_px[i]) doubles += 4 * planes_at(loose_arrays, ex.loose_known, i), ++counted;
  }
  if (counted != n_explicit || r.at + doubles * sizeof(double) > payload.size()) return false;
  // Each pixel written from its stored values or the clear colour. Without loose arrays (every
  // loose band still to be computed), three planes
  const std::size_t n_planes = loose_arrays ? 5 : 3;
  double* planes[5] = {};
  for (std::size_t p = 0; p < n_planes; ++p) {
    (ex.*kPlanes[p]).resize(4 * px);
    planes[p] = (ex.*kPlanes[p]).data();
  }
  for (std::size_t p = n_planes; p < 5; ++p) (ex.*kPlanes[p]).clear();
  const double background[4] = {clear.x, clear.y, clear.z, clear.w};
  ex.coverage.resize(px);
  const auto fill = [&](std::size_t from, std::size_t to, const char* d) {
    for (std::size_t i = from; i < to; ++i) {
      if (cov[i] > 2) return false;
      ex.coverage[i] = static_cast<ref::Coverage>(cov[i]);
      if (explicit_px[i]) {
        // 20 or 12 doubles, not aligned: by memcpy; a loose band still to be computed is the tight
        const std::size_t stored = planes_at(loose_arrays, ex.loose_known, i);
        for (std::size_t p = 0; p < n_planes; ++p)
          std::memcpy(planes[p] + 4 * i, d + 4 * (p < stored ? p : p - 2) * sizeof(double), 4 * sizeof(double));
        d += 4 * stored * sizeof(double);
      } else {
        for (std::size_t p = 0; p < n_planes; ++p) std::memcpy(planes[p] + 4 * i, background, sizeof background);
      }
    }
    return true;
  };
  const char* values = payload.data() + r.at;
  bool first_ok = true, second_ok = true;
  if (half < px) {
    beside([&] { first_ok = fill(0, half, values); },
           [&] { second_ok = fill(half, px, values + doubles_before_half * sizeof(double)); });
  } else {
    first_ok = fill(0, px, values);
  }
  if (!first_ok || !second_ok) return false;
  r.at += doubles * sizeof(double);
  ex.effects.mask = r.get<std::uint32_t>();
  ex.effects.light_count = r.get<std::int32_t>();
  ex.effects.infinite_viewer = r.get<std::uint8_t>() != 0;
  ex.effects.specular_ungated = r.get<std::uint8_t>() != 0;
  ex.effects.per_light_attenuation = r.get<std::uint8_t>() != 0;
  return r.ok && r.at == payload.size() && (ex.undefined.empty() || ex.undefined.size() == px);
}

}  // namespace

std::string expected_payload(const ref::Expected& ex, const ref::dvec4& clear) { return payload_of(ex, clear); }
bool expected_from_payload(std::string_view payload, ref::Expected& out, ref::Expected* recycle) {
  ref::Expected ex;
  if (recycle) {
    // The arrays the payload fills, with their memory; the rest of the image stays fresh
    for (ref::Plane ref::Expected::*plane : kPlanes) (ex.*plane).swap((*recycle).*plane);
    ex.coverage.swap(recycle->coverage);
    ex.undefined.swap(recycle->undefined);
    ex.loose_known.swap(recycle->loose_known);
    *recycle = ref::Expected{};
  }
  if (!expected_of(payload, ex)) return false;
  out = std::move(ex);
  return true;
}

namespace {

fs::path entry_path(const ReferenceCache& cache, const std::string& key) { return fs::path(cache.dir) / (key + ".ref"); }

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
  const auto v3s = [&](const std::vector<ref::dvec3>& v) {
    k.put(static_cast<std::uint64_t>(v.size()));
    for (const ref::dvec3& x : v) k.put3(x);
  };
  v3s(s.mesh.positions);
  v3s(s.mesh.normals);
  k.put(static_cast<std::uint64_t>(s.mesh.colors.size()));
  for (const ref::dvec4& x : s.mesh.colors) k.put4(x);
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
  // 128 bits: the word-wise hash with two seeds (the key holds the whole mesh: megabytes)
  return fmt::format("{:016x}{:016x}", checksum(k.b.data(), k.b.size()),
                     checksum(k.b.data(), k.b.size(), 0x9e3779b97f4a7c15ull));
}

bool load_expected(const ReferenceCache& cache, const std::string& key, ref::Expected& out, std::string& note,
                   ref::Expected* recycle) {
  note.clear();
  if (cache.dir.empty()) return false;
  const fs::path path = entry_path(cache, key);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  const auto ignored = [&](const std::string& why) {
    note = fmt::format("reference cache entry {} ignored ({}); the expected image is computed again", path.string(), why);
    return false;
  };
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const std::streamoff length = in.tellg();
  if (!in || length < 0 || length > (std::streamoff{1} << 34)) return ignored("it cannot be read");
  // Read once, into memory nothing initialises first, kept for the next entry this thread reads
  // (a warm run reads one after another: the same pages, no faults) unless it is large, and
  // parsed in place
  thread_local std::unique_ptr<char[]> buffer;
  thread_local std::size_t capacity = 0;
  constexpr std::size_t kKept = std::size_t{64} << 20;
  if (static_cast<std::size_t>(length) > capacity || capacity > kKept) {
    buffer.reset();
    capacity = 0;
    buffer.reset(new char[static_cast<std::size_t>(length)]);
    capacity = static_cast<std::size_t>(length);
  }
  in.seekg(0);
  in.read(buffer.get(), length);
  if (!in) return ignored("it cannot be read");
  const std::string_view file(buffer.get(), static_cast<std::size_t>(length));
  if (file.size() < sizeof kMagic || std::memcmp(file.data(), kMagic, sizeof kMagic) != 0)
    return ignored("not a shadecheck reference cache entry");
  Reader r{file};
  r.at = sizeof kMagic;
  const auto key_len = r.get<std::uint32_t>();
  if (!r.ok || key_len != key.size() || r.at + key_len > file.size() || file.compare(r.at, key_len, key) != 0)
    return ignored("its key is another's");
  r.at += key_len;
  const auto size = r.get<std::uint64_t>(), sum = r.get<std::uint64_t>();
  if (!r.ok || size != file.size() - r.at) return ignored("truncated");
  // The checksum on a thread of its own while the payload is parsed (which checks every size and
  // bound itself, so a corrupt payload parses into nothing worse than a wrong image); the image
  // is kept only if the checksum matches
  std::uint64_t got = 0;
  ref::Expected parsed;
  bool well_formed = false;
  beside([&] { got = checksum(file.data() + r.at, static_cast<std::size_t>(size)); },
         [&] { well_formed = expected_from_payload(file.substr(r.at), parsed, recycle); });
  if (got != sum) return ignored("its checksum does not match");
  if (!well_formed) return ignored("its contents are malformed");
  out = std::move(parsed);
  return true;
}

std::string store_expected(const ReferenceCache& cache, const std::string& key, const ref::Expected& ex,
                           const ref::dvec4& clear) {
  if (cache.dir.empty()) return {};
  std::error_code ec;
  fs::create_directories(cache.dir, ec);
  const std::string payload = payload_of(ex, clear);
  Bytes head;
  head.b.append(kMagic, sizeof kMagic);
  head.put(static_cast<std::uint32_t>(key.size()));
  head.b += key;
  head.put(static_cast<std::uint64_t>(payload.size())), head.put(checksum(payload.data(), payload.size()));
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
                                    ref::Expected* recycle) {
  hit = false;
  note.clear();
  if (cache.dir.empty()) return expected_image(c, mediump_shader, false, vertex_snap_px, loose_on_demand);
  const std::string key = expected_image_key(c, mediump_shader, vertex_snap_px, loose_on_demand);
  ref::Expected ex;
  if (load_expected(cache, key, ex, note, recycle)) {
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
