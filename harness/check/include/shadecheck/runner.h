// The runner: every case (and every mutant against the cases it names) on every target, in worker
// processes (one context each, compiled programs reused) that stream each result back; a run
// that hangs or kills its worker costs that run only. It writes no file itself: its caller
// hands it the image writer (ImageWriter) and takes each result as it comes (on_result).
#pragma once

#include <csignal>
#include <functional>
#include <string>
#include <vector>

#include "shadecheck/case_file.h"
#include "shadecheck/reference_cache.h"
#include "shadecheck/compare.h"
#include "shadecheck/image.h"
#include "shadecheck/reference/raster.h"
#include "shadecheck/renderer.h"

namespace shadecheck {

struct CaseResult;

// Writes a run's images into `dir` and returns the names of the files written. The runner does
// not write images itself: its caller hands it the writer of the layer that owns images
// (report.h's write_case_images), or none.
using ImageWriter = std::function<std::vector<std::string>(const std::string& dir, const ref::Expected& expected,
                                                           const Image& actual, const CompareResult& cmp, Target target,
                                                           const Tolerance& tol)>;

// Which runs get image files (run --images): those someone will look at by default, the runs
// whose outcome is not the one wanted (a case's run that did not pass, a mutant's that was not
// caught); or every run; or none.
enum class ImagePolicy { failures, all, none };
const char* image_policy_name(ImagePolicy p);
// Whether a run with this outcome gets its images under `policy`
bool wants_images(ImagePolicy policy, const CaseResult& r);

struct RunOptions {
  std::vector<std::string> paths;
  std::string filter = "*";           // glob over case names
  int shard = 1, shards = 1;          // run the cases k with k % shards == shard - 1 (after the filter)
  std::string out_dir;                // empty: write nothing
  std::vector<Target> targets = {Target::rgba32f, Target::rgba8};
  std::string backend = "osmesa";
  BackendOptions backend_options;
  ImageWriter write_images;           // empty: no images
  ImagePolicy images = ImagePolicy::failures;  // which runs the writer is called for
  ReferenceCache reference_cache;     // expected images kept on disk between runs (empty dir: none)
  // Each run of a case gets at most this many seconds (wall clock), its first in a process 2 s
  // more for the context: the cases run in a worker process that the runner kills and replaces
  // when a case hangs (verdict timeout) or crashes it (verdict crash). 0: in this process, no limit.
  double case_timeout = 60.0;
  // Called in the runner's process as things happen: the driver once it is known, each result
  // the moment it exists (to print it, to journal it)
  std::function<void(const DriverInfo&)> on_driver;
  std::function<void(const CaseResult&)> on_result;
  // Set (by a signal handler) to stop: the run in flight is abandoned, the report keeps what is done
  const volatile std::sig_atomic_t* stop = nullptr;
};

struct Timings {
  double reference = 0.0, compile = 0.0, draw = 0.0, compare = 0.0, write = 0.0;
  [[nodiscard]] double total() const { return reference + compile + draw + compare + write; }
};

struct CaseResult {
  std::string id;          // "seed.lighted_cube[rgba8]" or "seed.lighted_cube@mutants.x[rgba8]"
  std::string case_name;
  std::string mutant;      // empty for the case's own shaders
  std::string mistake;
  std::string case_file, case_hash;
  std::string shader_hash;  // FNV-1a 64 of the vertex and fragment sources as compiled
  std::string vertex_path, fragment_path;
  Target target = Target::rgba32f;
  std::string effects;
  Verdict verdict = Verdict::pass;
  std::string reason;
  // not-applicable because the uniform of a term is declared but unused: the catalogue's name of
  // leaving that term out ("no_specular"), which grading names
  std::string term_left_out;
  bool reference_cached = false;  // the expected image this run paid for came from the reference cache
  std::string log;         // driver log of a compile or link error
  bool has_compare = false;
  CompareResult cmp;
  Tolerance tolerance;
  Timings time;
  std::vector<std::string> images;  // written files, relative to the output folder
  Image actual;                     // what GL drew, where run_case was asked to keep it
  std::string image_hash;           // FNV-1a 64 of the drawn pixels as stored: "changed at all"
  std::string write_error;          // the images could not be written (the verdict stands)
};

struct MutantSummary {
  std::string name, mistake, file;
  int runs = 0, failed = 0;
  [[nodiscard]] bool caught() const { return failed > 0; }
};

struct RunReport {
  DriverInfo driver;
  std::string lp_num_threads;
  std::string cpu;
  std::vector<CaseResult> results;
  std::vector<MutantSummary> mutants;
  double wall_seconds = 0.0;
  double context_seconds = 0.0;  // opening the backend and making the context
  double load_seconds = 0.0;     // reading and parsing the case files
  std::vector<std::string> input_errors;  // bad case files and such, each "file:line: message"
  std::size_t planned = 0;                // runs selected; results.size() == planned unless stopped
  std::string interrupted;                // "SIGINT" and the like where the run was stopped
  // 0 all good, 1 a case failed or a mutant was not caught, 2 bad input or environment
  [[nodiscard]] int exit_code() const;
};

// Runs one case on one target with the given shaders: the case's own (mutant == nullptr) or a
// mutant's. `expected` is the reference's image of the case, shared by every run of it; where its
// loose band was left to be computed on demand, the run computes it where its image needs it.
CaseResult run_case(Renderer& renderer, const CaseSpec& c, ref::Expected& expected, const MutantSpec* mutant,
                    Target t, const std::string& out_dir, const ImageWriter& write_images, bool keep_actual = false,
                    ImagePolicy images = ImagePolicy::all);

// The expected image of a case (value, bands, coverage): what `run` and `grade` both judge
// against. Mediump bands where the case asks for them ([shader] precision = "mediump") or where
// the shader computes in mediump in an ES context (precision.h). The per-fragment bands are
// computed on SIMD lanes (band_lanes.h); `scalar_bands` takes the scalar path they are checked
// against, which gives the same image bit for bit. `vertex_snap_px`: the drawing GL's
// (Backend::vertex_snap_px; 0: the reference's own assumptions). `loose_on_demand`: the loose
// band left to be computed where a run's image needs it (RasterOptions::loose; run_case does it),
// as the runner judges; off, everywhere, for whoever reads the whole image.
ref::Expected expected_image(const CaseSpec& c, bool mediump_shader = false, bool scalar_bands = false,
                             double vertex_snap_px = 0.0, bool loose_on_demand = false);
// The reference's options for that image (precision, frame, lanes, edge margin): what the
// reference cache's key reads too.
ref::RasterOptions reference_options(const CaseSpec& c, bool mediump_shader = false, bool scalar_bands = false,
                                     double vertex_snap_px = 0.0, bool loose_on_demand = false);

// Loads the suite and runs it. Throws EnvironmentError when no context can be made; input errors
// of single files are collected in the report and the rest goes on.
RunReport run_suite(const RunOptions& options);

std::string cpu_model();

}  // namespace shadecheck
