// A whole page's capture (browser.h) read as a scene: the scene the
// page asked for, which the drawing is judged against, and the scene check, which holds it to the
// assignment's case quantity by quantity, in a student's words.
#pragma once

#include <string>
#include <vector>

#include "shadecheck/browser.h"
#include "shadecheck/case_file.h"
#include "shadecheck/profile.h"
#include "shadecheck/reference/scene.h"

namespace shadecheck {

struct PageScene {
  ref::Scene scene;                   // what the page asked for: the drawing's reference renders it
  std::vector<std::string> findings;  // each quantity where the page's scene is not the case's, in words
  std::string not_judged;             // non-empty: the drawing cannot be judged against a reference, why
  std::vector<std::string> notes;     // what was read how ("u_NormalMatrix is not read: ...")
  std::string vertex_source, fragment_source;
};

// The draw the page made (the first of the frame; more are said as a note) read through the
// profile's names, against case `c`.
PageScene page_scene(const PageCapture& cap, const Profile& profile, const CaseSpec& c);

}  // namespace shadecheck
