// What keeps untrusted names and text harmless: the grammar of case and mutant names, output
// paths confined to the output folder, submission names safe as folder names, and text made
// safe for JSON (valid UTF-8) and for a terminal (no control sequences).
#pragma once

#include <cstddef>
#include <set>
#include <string>

namespace shadecheck {

inline constexpr std::size_t kMaxNameLength = 128;

// A case or mutant name: lowercase dotted, "seed.lighted_cube": segments of [a-z0-9_-]
// separated by single dots, no empty segment (so no "..", no leading or trailing dot), at most
// kMaxNameLength characters. Returns an empty string when `name` fits, else why not.
std::string name_problem(const std::string& name);

// `dir/rel`, where `rel` is a relative path of plain components (no "..", no ".", no empty
// component, no NUL, each at most 255 bytes). Throws EnvironmentError naming the path otherwise:
// nothing derived from input may write outside `dir`.
std::string confined_path(const std::string& dir, const std::string& rel);

// A folder name made from a submission's file or folder name: letters, digits, '.', '_' and '-'
// kept, anything else '_', never "." or "..", at most 64 bytes; unique among `taken` (a suffix
// -2, -3, ... where needed), and added to it.
std::string unique_folder_name(const std::string& raw, std::set<std::string>& taken);

// Valid UTF-8: each invalid byte becomes U+FFFD (what JSON output needs: nlohmann throws on
// invalid UTF-8).
std::string utf8_clean(const std::string& s);

// Safe to print: control characters other than newline and tab (ESC above all: a student's
// #error text must not drive the grader's terminal) shown as \xNN; also valid UTF-8.
std::string terminal_safe(const std::string& s);

}  // namespace shadecheck
