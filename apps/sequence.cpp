#include "sequence.h"

#include <cerrno>
#include <cstdlib>

#include "core/text.h"
#include "scene/animation.h"

namespace ff {

namespace {

bool parse_int(const std::string& s, int64_t& out) {
    if (s.empty() || s.size() > 12) return false;
    for (char c : s)
        if (c < '0' || c > '9') return false;
    out = std::strtoll(s.c_str(), nullptr, 10);
    return true;
}

}  // namespace

std::vector<int64_t> FrameRange::frames() const {
    std::vector<int64_t> out;
    for (int64_t f = first; f <= last; f += step) out.push_back(f);
    return out;
}

std::optional<std::string> parse_frame_range(const char* text, FrameRange& out) {
    const std::string expected =
        "A-B, A-B:STEP or scene[:STEP], frames 0 <= A <= B <= " + std::to_string(max_frame) + ", STEP >= 1";
    if (!text) return expected;
    std::string s = text, range = s, step = "1";
    if (size_t colon = s.find(':'); colon != std::string::npos) {
        range = s.substr(0, colon);
        step = s.substr(colon + 1);
    }
    if (range == "scene") {
        FrameRange r;
        r.from_scene = true;
        if (!parse_int(step, r.step) || r.step < 1) return expected;
        out = r;
        return std::nullopt;
    }
    std::string a = range, b = range;
    if (size_t dash = range.find('-'); dash != std::string::npos) {
        a = range.substr(0, dash);
        b = range.substr(dash + 1);
    }
    FrameRange r;
    if (!parse_int(a, r.first) || !parse_int(b, r.last) || !parse_int(step, r.step) || r.first > r.last ||
        r.last > max_frame || r.step < 1)
        return expected;
    out = r;
    return std::nullopt;
}

Result<std::vector<int64_t>> slurm_array_chunk(const std::vector<int64_t>& frames,
                                               const std::function<const char*(const char*)>& env) {
    auto number = [&](const char* name, int64_t& out, bool required) -> Result<bool> {
        const char* v = env(name);
        if (!v) {
            if (required) return fail(std::string("--slurm-array: ") + name + " is not set");
            return false;
        }
        if (!parse_int(v, out)) return fail(std::string("--slurm-array: ") + name + ": expected a non-negative integer, got " + quote_value(v));
        return true;
    };
    if (!env("SLURM_ARRAY_TASK_ID"))
        return fail("--slurm-array: not inside a Slurm job array (SLURM_ARRAY_TASK_ID is not set; submit with "
                    "sbatch --array=0-N ...)");
    int64_t id = 0, min = 0, max = 0, count = 0, step = 1;
    FF_TRY(has_id, number("SLURM_ARRAY_TASK_ID", id, true));
    FF_TRY(has_min, number("SLURM_ARRAY_TASK_MIN", min, true));
    FF_TRY(has_step, number("SLURM_ARRAY_TASK_STEP", step, false));
    FF_TRY(has_count, number("SLURM_ARRAY_TASK_COUNT", count, false));
    (void)has_id;
    (void)has_min;
    (void)has_step;
    if (step < 1) return fail("--slurm-array: SLURM_ARRAY_TASK_STEP: expected a positive integer, got 0");
    if (!has_count) {
        FF_TRY(has_max, number("SLURM_ARRAY_TASK_MAX", max, false));
        if (!has_max) return fail("--slurm-array: neither SLURM_ARRAY_TASK_MAX nor SLURM_ARRAY_TASK_COUNT is set");
        if (max < min) return fail("--slurm-array: SLURM_ARRAY_TASK_MAX is below SLURM_ARRAY_TASK_MIN");
        count = (max - min) / step + 1;
    }
    if (id < min || (id - min) % step != 0 || (id - min) / step >= count || count < 1)
        return fail("--slurm-array: SLURM_ARRAY_TASK_ID " + std::to_string(id) + " is not one of the array's tasks");
    const int64_t task = (id - min) / step;
    const int64_t n = int64_t(frames.size()), base = n / count, extra = n % count;
    const int64_t begin = task * base + std::min(task, extra), size = base + (task < extra ? 1 : 0);
    return std::vector<int64_t>(frames.begin() + begin, frames.begin() + begin + size);
}

}  // namespace ff
