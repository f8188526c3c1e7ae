#include "shadecheck/safety.h"

#include <fmt/format.h>

#include "shadecheck/errors.h"

namespace shadecheck {

std::string name_problem(const std::string& name) {
  if (name.empty()) return "a name must not be empty";
  if (name.size() > kMaxNameLength) return fmt::format("a name has at most {} characters, not {}", kMaxNameLength, name.size());
  bool segment_empty = true;
  for (char c : name) {
    if (c == '.') {
      if (segment_empty) return "a name is dotted segments: no empty segment (no leading, trailing or double dot)";
      segment_empty = true;
      continue;
    }
    const bool ok = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!ok) return "a name uses lowercase letters, digits, '_' and '-' in dot-separated segments (e.g. seed.lighted_cube)";
    segment_empty = false;
  }
  if (segment_empty) return "a name is dotted segments: no empty segment (no leading, trailing or double dot)";
  return {};
}

std::string confined_path(const std::string& dir, const std::string& rel) {
  const auto refuse = [&](const char* why) {
    throw EnvironmentError(fmt::format("refusing to write '{}' under {}: {}", terminal_safe(rel), dir, why));
  };
  if (rel.empty()) refuse("an empty path");
  if (rel.front() == '/') refuse("an absolute path");
  std::size_t start = 0;
  while (start <= rel.size()) {
    std::size_t end = rel.find('/', start);
    if (end == std::string::npos) end = rel.size();
    const std::string part = rel.substr(start, end - start);
    if (part.empty()) refuse("an empty path component");
    if (part == "." || part == "..") refuse("a '.' or '..' component would leave the output folder");
    if (part.size() > 255) refuse("a path component longer than 255 bytes");
    if (part.find('\0') != std::string::npos) refuse("a NUL byte in the path");
    start = end + 1;
  }
  return dir + "/" + rel;
}

std::string unique_folder_name(const std::string& raw, std::set<std::string>& taken) {
  std::string base;
  for (char c : raw) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
                    c == '-';
    base += ok ? c : '_';
    if (base.size() >= 64) break;
  }
  // Never ".", "..", or hidden: a leading dot becomes '_'
  if (base.empty()) base = "submission";
  if (base.front() == '.') base.front() = '_';
  std::string name = base;
  for (int k = 2; taken.count(name); ++k) name = fmt::format("{}-{}", base, k);
  taken.insert(name);
  return name;
}

std::string utf8_clean(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = p[i];
    std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool ok = len > 0 && i + len <= n;
    for (std::size_t k = 1; ok && k < len; ++k) ok = (p[i + k] & 0xC0) == 0x80;
    if (ok && len > 1) {
      // No overlong forms, no surrogates, nothing above U+10FFFF
      std::uint32_t cp = c & (0x7F >> len);
      for (std::size_t k = 1; k < len; ++k) cp = (cp << 6) | (p[i + k] & 0x3F);
      static const std::uint32_t min_cp[] = {0, 0, 0x80, 0x800, 0x10000};
      ok = cp >= min_cp[len] && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF);
    }
    if (ok) {
      out.append(s, i, len);
      i += len;
    } else {
      out += "\xEF\xBF\xBD";
      ++i;
    }
  }
  return out;
}

std::string terminal_safe(const std::string& s) {
  const std::string u = utf8_clean(s);
  std::string out;
  out.reserve(u.size());
  for (char ch : u) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && c != '\n' && c != '\t') || c == 0x7F) out += fmt::format("\\x{:02x}", c);
    else out += ch;
  }
  // C1 controls (U+0080..U+009F, CSI among them) as well
  for (std::size_t at = out.find("\xC2"); at != std::string::npos; at = out.find("\xC2", at + 1)) {
    if (at + 1 >= out.size()) break;
    const auto c1 = static_cast<unsigned char>(out[at + 1]);
    if (c1 >= 0x80 && c1 <= 0x9F) out.replace(at, 2, fmt::format("\\u{:04x}", c1));
  }
  return out;
}

}  // namespace shadecheck
