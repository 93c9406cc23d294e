// FrameStats as the --stats JSON file holds them, and the per-pass medians over several frames.
#pragma once

#include <string>
#include <vector>

#include "render/settings.h"

namespace ff {

// The JSON text of one frame's stats (keys in a fixed order; README "Statistics").
std::string stats_json(const FrameStats& stats);

// Per-pass medians over runs, and of the frame totals; the counts are those of the last run (they do not change
// between frames of one renderer).
FrameStats median_stats(const std::vector<FrameStats>& runs);

}  // namespace ff
