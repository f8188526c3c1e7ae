// Which catalogued mistakes a case can tell from the correct shader: each mistake's image
// (reference/mistakes.h) judged against the case's own bands and tolerance, as a shader that
// drew it would be. Computed, never claimed (docs/case-matrix.md).
#pragma once

#include <string>
#include <vector>

#include "shadecheck/case_file.h"
#include "shadecheck/compare.h"
#include "shadecheck/reference/mistakes.h"

namespace shadecheck {

struct CaseSensitivity {
  std::string case_name;
  std::vector<ref::Mistake> applies;   // the mistake changes something the scene uses
  std::vector<ref::Mistake> detected;  // ... and its image fails the case on the target
  [[nodiscard]] bool detects(ref::Mistake m) const;
};

// The case as given (an assignment's required model already applied to its scene).
CaseSensitivity case_sensitivity(const CaseSpec& c, Target t = Target::rgba32f);

// Every case of the suite, in its order.
std::vector<CaseSensitivity> suite_sensitivity(const Suite& suite, Target t = Target::rgba32f);

// The cases x mistakes table (Markdown): x where the case fails the mistake, . where the mistake
// applies but draws an image inside the case's band, blank where it changes nothing; then, per
// mistake, how many cases detect it.
std::string sensitivity_markdown(const std::vector<CaseSensitivity>& rows);

// What a case claims to expose and the matrix does not show, one line each ("case: claims ... by
// ..."): the `detects` key of its file, and the sensitivities its effects and description imply
// (a distance term: leaving it out shows; "the normal matrix matters": the model matrix for
// normals shows).
std::vector<std::string> unshown_claims(const CaseSpec& c, const CaseSensitivity& s);

// The catalogued mistakes that apply to some case of the list but that no case detects: what an
// assignment of these cases cannot tell from a correct shader.
std::vector<ref::Mistake> undetectable(const std::vector<CaseSensitivity>& rows);

}  // namespace shadecheck
