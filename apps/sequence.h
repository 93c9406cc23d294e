// Frame ranges for filiform-render (--frame-range A-B[:STEP]) and their split over a Slurm job array
// (--slurm-array). Kept apart from main() so that both can be tested on their own (tests/cli/test_sequence.cpp).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/result.h"

namespace ff {

struct FrameRange {
    int64_t first = 1, last = 1, step = 1;
    bool from_scene = false;  // "scene": first and last are the scene's own (scene_frame_range), step as given
    std::vector<int64_t> frames() const;  // first, first + step, ... <= last
};

// "A-B", "A-B:STEP", "A" (one frame) or "scene[:STEP]" (the scene's own range, resolved once it is read):
// 0 <= A <= B <= max_frame, STEP >= 1. The error is what was expected.
std::optional<std::string> parse_frame_range(const char* text, FrameRange& out);

// The frames that this task of a Slurm job array renders: `frames` cut into as many contiguous chunks as the
// array has tasks, in task order, the first (size % tasks) chunks one frame longer. The task comes from
// SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_MAX or SLURM_ARRAY_TASK_COUNT (and
// SLURM_ARRAY_TASK_STEP, 1 when unset), read through `env` (getenv in the app). An error names the variable,
// or says that this is not an array job.
Result<std::vector<int64_t>> slurm_array_chunk(const std::vector<int64_t>& frames,
                                               const std::function<const char*(const char*)>& env);

}  // namespace ff
