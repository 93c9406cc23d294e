#include "render/frame_stats.h"

#include <algorithm>

#include <nlohmann/json.hpp>

namespace ff {

std::string stats_json(const FrameStats& s) {
    nlohmann::ordered_json passes = nlohmann::ordered_json::object();
    for (const auto& [name, ms] : s.passes) passes[name] = ms;
    nlohmann::ordered_json startup = nlohmann::ordered_json::object();
    for (const auto& [name, ms] : s.startup) startup[name] = ms;
    nlohmann::ordered_json j = {
        {"device", s.device},
        {"surface_path", s.surface_path},
        {"width", s.width},
        {"height", s.height},
        {"passes_ms", passes},
        {"gpu_ms", s.gpu_ms},
        {"wall_ms", s.wall_ms},
        {"startup_ms", startup},
        {"triangles", s.triangles},
        {"strands", s.strands},
        {"segments", s.segments},
        {"fragments", s.fragments},
        {"depth_culled", s.depth_culled},
        {"pool_overflow", s.pool_overflow},
        {"pixel_overflow", s.pixel_overflow},
        {"max_list", s.max_list},
        {"bands", s.bands},
        {"retries", s.retries},
        {"pool_bytes", s.pool_bytes},
        {"visibility", s.visibility},
        {"visibility_bytes", s.visibility_bytes},
        {"tiles", s.tiles},
        {"tile_entries", s.tile_entries},
        {"tile_batches", s.tile_batches},
        {"pixels_done", s.pixels_done},
        {"tiles_done", s.tiles_done},
        {"hidden", s.hidden},
        {"entry_overflow", s.entry_overflow},
        {"tiles_redone", s.tiles_redone},
        {"entries_occluded", s.entries_occluded},
        {"surface_refined", s.surface_refined},
        {"points_relit", s.points_relit},
        {"points_shaded", s.points_shaded},
        {"device_bytes", s.device_bytes},
        {"device_allocations", s.device_allocations},
        {"lod",
         {{"strands", s.lod_strands},
          {"culled", s.lod_culled},
          {"thinned", s.lod_thinned},
          {"segments", s.lod_segments},
          {"simplified", s.lod_simplified}}},
    };
    // A device name is the driver's text: replaced, not thrown on, if it is not valid UTF-8.
    return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

static double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

FrameStats median_stats(const std::vector<FrameStats>& runs) {
    if (runs.empty()) return {};
    FrameStats m = runs.back();
    for (size_t p = 0; p < m.passes.size(); ++p) {
        std::vector<double> v;
        for (const FrameStats& r : runs)
            if (p < r.passes.size()) v.push_back(r.passes[p].second);
        m.passes[p].second = median(v);
    }
    std::vector<double> gpu, wall;
    for (const FrameStats& r : runs) {
        gpu.push_back(r.gpu_ms);
        wall.push_back(r.wall_ms);
    }
    m.gpu_ms = median(gpu);
    m.wall_ms = median(wall);
    return m;
}

}  // namespace ff
