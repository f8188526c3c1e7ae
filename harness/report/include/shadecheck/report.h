// Reporters: the terminal line per case, results.json (schema "shadecheck.results", version 1),
// and the images of a case.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "shadecheck/case_file.h"
#include "shadecheck/runner.h"

namespace shadecheck {

inline constexpr int kResultsSchemaVersion = 1;
// results.jsonl, the journal `run --out` appends to as each result exists: line 1 the header
// (schema "shadecheck.journal"), then the producer, the input errors, one line per result (as
// in results.json), and an "end" line when the run completed.
inline constexpr int kJournalSchemaVersion = 1;

// Escapes text for HTML (element content and quoted attributes): student text, case names.
std::string html_escape(const std::string& s);

std::string terminal_line(const CaseResult& r);
std::string summary_line(const RunReport& report);
// Where the run's time went, summed over its runs: "Time: reference 4.1 s, compile 0.9 s, draw
// 1.2 s, compare 0.8 s, write 0.3 s (images for 12 of 206 runs: --images failures)"
std::string time_line(const RunReport& report, const std::string& images_note);
nlohmann::json results_json(const RunReport& report);
// One result as results.json (and the journal) holds it.
nlohmann::json case_json(const CaseResult& r);
// `extra`: more top-level keys (a run against a baseline adds "baseline").
void write_results_json(const RunReport& report, const std::string& path,
                        const nlohmann::json& extra = nlohmann::json::object());
// JUnit XML (the schema Jenkins, GitLab and GitHub test reporters read): a test suite "cases" with
// one test case per case run (failure: fail, crash, timeout; error: compile, interface or case
// errors; skipped: not applicable; warn passes with the reason in system-out) and a suite
// "mutants" with one test case per mutant (failure: not caught). Input errors are errors of a
// test case named after the file.
// The cases x effects matrix of a suite, as a Markdown table (docs/case-matrix.md is this, for
// cases/), or as plain lines "name  effects".
std::string effects_matrix_markdown(const Suite& suite);
std::string case_list(const Suite& suite);

void write_junit_xml(const RunReport& report, const std::string& path);
// results.csv: one row per run: id, case, target, mutant, status, seconds, max_error, unit,
// image_hash (the verdict names: pass, warn, fail, crash, timeout, not-applicable, ...).
void write_results_csv(const RunReport& report, const std::string& path);
// Reads a results.json, or a journal (results.jsonl: a run killed midway reads as interrupted,
// exit code 2); throws InputError naming a file that is not one (or of a newer schema).
nlohmann::json read_results_file(const std::string& path);

// Writes expected.png, actual.png, error.png (heat map), coverage.png, and for RGBA32F also
// expected.exr and actual.exr, into `dir`; returns the file names written.
std::vector<std::string> write_case_images(const std::string& dir, const ref::Expected& ex, const Image& actual,
                                           const CompareResult& cmp, Target target, const Tolerance& tol);

// OpenImageIO: write an RGBA float image (PNG as 8 bits, EXR as float). Throws EnvironmentError.
void write_image(const std::string& path, int width, int height, int channels, const float* data);

}  // namespace shadecheck
