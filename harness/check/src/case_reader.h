// The case-file reader's parts (private to the check layer): a Reader that reads typed values
// out of a parsed TOML document naming file and line in every error, and the readers of a scene's
// parts (mesh, transform, camera, light, tolerance). case_file.cpp assembles cases and mutants
// from them.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "shadecheck/case_file.h"
#include "shadecheck/errors.h"
#include "shadecheck/golden.h"
#include "shadecheck/reference/scene.h"

namespace shadecheck::detail {

namespace fs = std::filesystem;
using ref::dvec3;
using ref::dvec4;

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Reads typed values out of a parsed TOML document, naming file and line in every error.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const toml::node* node, const std::string& msg) const {
    throw InputError(file_, node ? static_cast<int>(node->source().begin.line) : 0, msg);
  }
  [[noreturn]] void fail_line(int line, const std::string& msg) const { throw InputError(file_, line, msg); }

  // Rejects keys not in `allowed` (catches typos such as 'lihgt').
  void only(const toml::table& t, const std::string& where, std::initializer_list<const char*> allowed) const {
    for (const auto& [k, v] : t) {
      const std::string_view key = k.str();  // (a structured binding cannot be captured before C++20 in clang 14)
      const bool known = std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; });
      if (!known) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(&v, fmt::format("unknown key '{}' in {} (known keys: {})", k.str(), where, list));
      }
    }
  }

  const toml::table* table(const toml::table& t, const char* key, bool required, const std::string& where) const {
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) fail_line(line_of(t), fmt::format("missing table [{}]{}", key, where.empty() ? "" : " in " + where));
      return nullptr;
    }
    if (!n->is_table()) fail(n, fmt::format("'{}' must be a table", key));
    return n->as_table();
  }

  double number(const toml::node& n, const std::string& what) const {
    double v;
    if (auto i = n.value_exact<std::int64_t>()) v = static_cast<double>(*i);
    else if (auto d = n.value_exact<double>()) v = *d;
    else fail(&n, fmt::format("{} must be a number", what));
    if (!std::isfinite(v)) fail(&n, fmt::format("{} is {}: parameters must be finite", what, v));
    return v;
  }

  std::optional<double> opt_number(const toml::table& t, const char* key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    return number(*n, fmt::format("'{}'", key));
  }
  double number(const toml::table& t, const char* key, double fallback) const {
    return opt_number(t, key).value_or(fallback);
  }
  double req_number(const toml::table& t, const char* key, const std::string& where) const {
    auto v = opt_number(t, key);
    if (!v) fail_line(line_of(t), fmt::format("missing number '{}' in {}", key, where));
    return *v;
  }

  std::vector<double> numbers(const toml::node& n, const std::string& what, std::size_t min, std::size_t max) const {
    const toml::array* a = n.as_array();
    if (!a) fail(&n, fmt::format("{} must be an array of numbers", what));
    if (a->size() < min || a->size() > max)
      fail(&n, min == max ? fmt::format("{} must have {} numbers, not {}", what, min, a->size())
                          : fmt::format("{} must have {} to {} numbers, not {}", what, min, max, a->size()));
    std::vector<double> out;
    for (const toml::node& e : *a) out.push_back(number(e, what));
    return out;
  }

  std::optional<dvec3> opt_vec3(const toml::table& t, const char* key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    auto v = numbers(*n, fmt::format("'{}'", key), 3, 3);
    return dvec3(v[0], v[1], v[2]);
  }
  dvec3 vec3(const toml::table& t, const char* key, dvec3 fallback) const { return opt_vec3(t, key).value_or(fallback); }
  dvec3 req_vec3(const toml::table& t, const char* key, const std::string& where) const {
    auto v = opt_vec3(t, key);
    if (!v) fail_line(line_of(t), fmt::format("missing '{}' (3 numbers) in {}", key, where));
    return *v;
  }

  // A colour or reflection coefficient: each channel in [lo, hi].
  dvec3 color(const toml::table& t, const char* key, dvec3 fallback, double hi) const {
    auto v = opt_vec3(t, key);
    if (!v) return fallback;
    for (int c = 0; c < 3; ++c)
      if ((*v)[c] < 0.0 || (*v)[c] > hi)
        fail(t.get(key), hi == 1.0 ? fmt::format("'{}' channels must lie in [0, 1]", key)
                                   : fmt::format("'{}' channels must be >= 0", key));
    return *v;
  }

  std::optional<std::string> opt_string(const toml::table& t, const char* key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    auto s = n->value_exact<std::string>();
    if (!s) fail(n, fmt::format("'{}' must be a string", key));
    return *s;
  }
  std::string req_string(const toml::table& t, const char* key, const std::string& where) const {
    auto s = opt_string(t, key);
    if (!s) fail_line(line_of(t), fmt::format("missing string '{}' in {}", key, where));
    return *s;
  }
  std::string choice(const toml::table& t, const char* key, std::initializer_list<const char*> options,
                     const char* fallback) const {
    auto s = opt_string(t, key);
    if (!s) return fallback;
    for (const char* o : options)
      if (*s == o) return *s;
    std::string list;
    for (const char* o : options) list += (list.empty() ? "" : ", ") + std::string(o);
    fail(t.get(key), fmt::format("'{}' must be one of {}, not '{}'", key, list, *s));
  }
  bool boolean(const toml::table& t, const char* key, bool fallback) const {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    auto b = n->value_exact<bool>();
    if (!b) fail(n, fmt::format("'{}' must be true or false", key));
    return *b;
  }
  int integer(const toml::table& t, const char* key, int fallback, int lo, int hi) const {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    auto i = n->value_exact<std::int64_t>();
    if (!i || *i < lo || *i > hi) fail(n, fmt::format("'{}' must be an integer in [{}, {}]", key, lo, hi));
    return static_cast<int>(*i);
  }

  // A shader path relative to the case file.
  // "golden" names the project's golden shader of that stage.
  ShaderFile shader(const toml::table& t, const char* key, const std::string& where, const ShaderFile& golden) const {
    const std::string rel = req_string(t, key, where);
    if (rel == "golden") return golden;
    const fs::path p = fs::path(file_).parent_path() / rel;
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) fail(t.get(key), fmt::format("cannot read shader '{}' ({}): no such file", rel, p.string()));
    return {p.lexically_normal().string(), read_text(p.string())};
  }

  static int line_of(const toml::table& t) { return static_cast<int>(t.source().begin.line); }
  [[nodiscard]] const std::string& file() const { return file_; }

 private:
  std::string file_;
};

ref::Mesh read_mesh(const Reader& r, const toml::table& t);
ref::dmat4 read_model(const Reader& r, const toml::table& t);
ref::Camera read_camera(const Reader& r, const toml::table& t, double aspect_default);
ref::Light read_light(const Reader& r, const toml::table& t);
Tolerance read_tolerance(const Reader& r, const toml::table* t, Target target);

}  // namespace shadecheck::detail
