// Shared by history.cpp and diff.cpp (private to the track layer).
#pragma once

#include <string>

#include "shadecheck/history.h"

namespace shadecheck::detail {

// Sets the run's passed / failed / other counts from its results' statuses.
void count_statuses(RunRecord& r);
// The UTC time `seconds` ago, ISO 8601 ("2026-12-16T15:08:59Z"): when a run that took that long began.
std::string utc_now_minus(double seconds);

}  // namespace shadecheck::detail
