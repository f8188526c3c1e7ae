// A cache of expected images on disk (issue 17): what a run's verdict needs of a case's expected
// image (the value, both bands, coverage, the undefined flags; not grading's per-term images), keyed by everything they are computed from: the
// scene's content (mesh, transforms, camera, lights, material, model variations, image size),
// the options of the render (precision, frame), and the reference's build (a hash of the sources
// of reference/, taken when CMake configures). Entries are written atomically and checked when
// read (magic, key, sizes, checksum); a corrupt or foreign entry is ignored with a note and the
// image recomputed, never trusted. The image is held as runs of background pixels (the clear
// colour, bands collapsed onto it) and of the others, whose doubles follow plane by plane,
// uncompressed: a read takes each plane's runs from the file straight into the image's planes,
// and checks them with xxHash's XXH3. The folder is kept under a size cap, oldest entries first out.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "shadecheck/case_file.h"
#include "shadecheck/reference/raster.h"

namespace shadecheck {

struct ReferenceCache {
  std::string dir;                         // empty: no cache
  std::uint64_t max_bytes = 2ull << 30;    // the folder's cap
};

// The key of a case's expected image: hex of a 128-bit hash over its inputs and the reference's
// build.
std::string expected_image_key(const CaseSpec& c, bool mediump_shader = false, double vertex_snap_px = 0.0,
                               bool loose_on_demand = false);
// The reference build's hash, as compiled in.
const char* reference_build_hash();

// Reads the entry of `key` into `out`: true where it is there and sound; false where there is
// none, or (with `note` set) where it was corrupt or foreign; `out` is untouched then.
// `recycle`: an image no longer wanted whose arrays the entry is read into (their memory already
// in use: a warm run's reads cost no zero-filling and, in a worker process, no page faults);
// its contents are gone afterwards, whatever the outcome. `leave_background`: the pixels the
// entry holds as background are left unwritten (ref::Expected::unwritten_background), for a
// reader that compares and may never write an image: they are two thirds of a typical image's
// pixels, and writing them most of a read's time.
bool load_expected(const ReferenceCache& cache, const std::string& key, ref::Expected& out, std::string& note,
                   ref::Expected* recycle = nullptr, bool leave_background = false);
// Writes the entry (a temporary file renamed into place), then trims the folder to its cap.
// Failures to write cost the cache its entry, never the run: they are returned as a note.
// `clear`: the scene's clear colour, which background pixels hold (they are stored as runs).
std::string store_expected(const ReferenceCache& cache, const std::string& key, const ref::Expected& ex, const ref::dvec4& clear);

// An entry's payload (what follows its header: sizes, planes, flags) and its parser, which
// load_expected runs on an entry whose checksum holds; the parser checks every size and index
// itself (the fuzz target drives it with damaged payloads). `clear`: as for store_expected.
std::string expected_payload(const ref::Expected& ex, const ref::dvec4& clear);
bool expected_from_payload(std::string_view payload, ref::Expected& out, ref::Expected* recycle = nullptr,
                           bool leave_background = false);
// The same parser on a payload that lies in an open file, `size` bytes from byte `offset` on, of
// which the first `in_memory` are read at once and the rest as the parser wants them, the
// pixels' values straight into the image's planes: how load_expected reads an entry. It accepts
// what expected_from_payload accepts, into the same image (the fuzz target compares the two); it
// is false, `out` untouched, also where the file cannot be read.
bool expected_from_file(int fd, std::uint64_t offset, std::size_t size, std::size_t in_memory, ref::Expected& out,
                        ref::Expected* recycle = nullptr, bool leave_background = false);

// The expected image through the cache: loaded where a sound entry exists, else computed and
// stored. `hit` says which; `note` carries what a user should hear (an entry ignored).
// `vertex_snap_px`, `mediump_shader`, `loose_on_demand`: as for expected_image; `recycle`,
// `leave_background`: as for load_expected (an image computed has all its pixels).
ref::Expected cached_expected_image(const ReferenceCache& cache, const CaseSpec& c, bool& hit, std::string& note,
                                    double vertex_snap_px = 0.0, bool mediump_shader = false,
                                    bool loose_on_demand = false, ref::Expected* recycle = nullptr,
                                    bool leave_background = false);

}  // namespace shadecheck
