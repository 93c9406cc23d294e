// The viewer's scripted mode (--frames N; viewer.h) and its measurements (--stats).
#include <algorithm>
#include <cstdio>

#include "io/output_file.h"
#include "viewer.h"

namespace ff::view {

namespace {

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

void Viewer::script_step() {
    const double t = now_s();
    auto next = [&](Phase p) {
        phase_ = p;
        phase_t_ = t;
    };
    switch (phase_) {
        case Phase::start:
            if (!settled()) return;
            next(Phase::orbit);
            next_step_t_ = t;
            orbit_t0_ = t;
            return;
        case Phase::orbit: {
            if (t < next_step_t_) return;
            next_step_t_ += 1.0 / script_input_hz;
            if (opt_.resize_w && steps_done_ == opt_.frames / 2) {
                glfwSetWindowSize(window_, int(opt_.resize_w), int(opt_.resize_h));
                // The X server answers asynchronously; give it a moment to report the new size.
                for (double until = now_s() + 3.0; now_s() < until;) {
                    int w = 0, h = 0;
                    glfwGetFramebufferSize(window_, &w, &h);
                    if (uint32_t(w) == opt_.resize_w && uint32_t(h) == opt_.resize_h) break;
                    glfwWaitEventsTimeout(0.02);
                }
            }
            scripted_input_ = true;
            camera_.orbit(opt_.orbit_deg / float(opt_.frames), 0.0f);
            touch();
            scripted_input_ = false;
            if (++steps_done_ == opt_.frames) {
                orbit_t1_ = now_s();
                next(Phase::settle);
            }
            return;
        }
        case Phase::settle:
            if (!settled()) return;
            next(opt_.interrupt ? Phase::interrupt : Phase::hold);
            if (opt_.interrupt) {
                // Orbit once more, then wait until the full frame of that view is well under way.
                camera_.orbit(1.0f, 0.0f);
                touch();
            }
            return;
        case Phase::interrupt: {
            const RenderWorker::Activity act = worker_->activity();
            // During one of the first three passes of the full frame of the view at rest, so that pass boundaries
            // are still ahead (the surface, shading and strand passes follow). The first pass alone, a few
            // milliseconds where the shadow buffers are small, was missed by the window's polling 20 times running
            // on a fast machine. Passes too quick to catch end first; then the view is turned again, 20 times at most.
            if (settled() && ++interrupt_tries_ < 20) {
                camera_.orbit(1.0f, 0.0f);
                touch();
                return;
            }
            if (!(act.busy && act.quality == Quality::full && requested_ && requested_->first == version_ &&
                  act.pass_index >= 1 && act.pass_index <= 3) && interrupt_tries_ < 20)
                return;
            camera_.orbit(opt_.orbit_deg >= 0.0f ? 2.0f : -2.0f, 0.0f);
            touch();
            opt_.interrupt = false;
            next(Phase::settle);
            return;
        }
        case Phase::hold:
            // The scene file may be edited (the reload tests): wait for it to rest for --hold seconds.
            if (t - std::max(phase_t_, last_scene_change_) < opt_.hold_s || !settled()) return;
            next(Phase::finish);
            return;
        case Phase::finish:
            if (opt_.screenshot.empty()) {
                next(Phase::done);
                return;
            }
            if (!screenshot_asked_) {
                screenshot_asked_ = true;
                if (last_full_version_ == version_) {
                    worker_->write(version_, {opt_.screenshot});
                } else {
                    fatal_ = true;
                    fatal_message_ = "the view has no full-quality frame to write";
                }
                return;
            }
            if (screenshot_written_) next(Phase::done);
            return;
        case Phase::done: return;
    }
}

Result<void> Viewer::write_stats(const std::string& path) const {
    // Frames per second shown while the scripted orbit moved the view: previews presented from its first input
    // to the first frame that showed its last.
    double orbit_end = orbit_t1_;
    std::vector<double> latencies;
    for (const Input& in : inputs_) {
        if (in.shown_t >= 0.0) latencies.push_back((in.shown_t - in.t) * 1e3);
        if (in.scripted_orbit && in.shown_t > orbit_end) orbit_end = in.shown_t;
    }
    uint32_t previews = 0;
    for (const Shown& s : shown_log_)
        if (s.quality == Quality::preview && s.presented >= orbit_t0_ && s.presented <= orbit_end) ++previews;
    const double orbit_s = orbit_end - orbit_t0_;
    // Redraws while a full or refining frame was being rendered.
    double busy_s = 0.0;
    uint32_t busy_redraws = 0, cancelled = 0;
    for (const Span& sp : spans_) {
        cancelled += sp.cancelled;
        if (sp.quality == Quality::preview) continue;
        busy_s += sp.finished - sp.started;
        for (double r : redraws_) busy_redraws += r >= sp.started && r < sp.finished;
    }
    const double t0 = redraws_.empty() ? 0.0 : redraws_.front();
    const double total_s = redraws_.size() > 1 ? redraws_.back() - t0 : 0.0;
    std::string j = "{\n";
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "  \"preview_fps\": %.3f,\n  \"input_latency_ms\": %.3f,\n  \"ui_hz\": %.3f,\n"
                  "  \"ui_hz_while_rendering\": %.3f,\n  \"ui_redraws_while_rendering\": %u,\n"
                  "  \"rendering_s\": %.4f,\n  \"cancelled_frames\": %u,\n  \"inputs\": %zu,\n",
                  orbit_s > 0.0 ? previews / orbit_s : 0.0, median(latencies),
                  total_s > 0.0 ? double(redraws_.size() - 1) / total_s : 0.0,
                  busy_s > 0.0 ? busy_redraws / busy_s : 0.0, busy_redraws, busy_s, cancelled, inputs_.size());
    j += buf;
    j += "  \"frames\": [";
    for (size_t i = 0; i < shown_log_.size(); ++i) {
        const Shown& s = shown_log_[i];
        std::snprintf(buf, sizeof buf,
                      "%s\n    {\"quality\": \"%s\", \"version\": %llu, \"width\": %u, \"height\": %u, "
                      "\"render_ms\": %.3f, \"gpu_ms\": %.3f, \"finished_s\": %.4f, \"shown_s\": %.4f}",
                      i ? "," : "", quality_name(s.quality), (unsigned long long)s.version, s.width, s.height,
                      (s.finished - s.started) * 1e3, s.gpu_ms, s.finished - t0,
                      s.presented < 0.0 ? -1.0 : s.presented - t0);
        j += buf;
    }
    j += "\n  ],\n  \"inputs_shown\": [";
    for (size_t i = 0; i < inputs_.size(); ++i) {
        const Input& in = inputs_[i];
        std::snprintf(buf, sizeof buf, "%s\n    {\"version\": %llu, \"t_s\": %.4f, \"latency_ms\": %.3f}", i ? "," : "",
                      (unsigned long long)in.version, in.t - t0, in.shown_t < 0.0 ? -1.0 : (in.shown_t - in.t) * 1e3);
        j += buf;
    }
    j += "\n  ],\n  \"reloads\": [";
    for (size_t i = 0; i < reloads_.size(); ++i) {
        std::snprintf(buf, sizeof buf, "%s\n    {\"ok\": %s, \"rss_kib\": %llu, \"load_ms\": %.3f}", i ? "," : "",
                      reloads_[i].ok ? "true" : "false", (unsigned long long)reloads_[i].rss_kib, reloads_[i].load_ms);
        j += buf;
    }
    std::snprintf(buf, sizeof buf, "\n  ],\n  \"redraw_ms\": %.3f,\n  \"encode_ms\": %.3f,\n  \"last_version\": %llu\n}\n",
                  median(present_ms_), median(encode_ms_), (unsigned long long)version_);
    j += buf;
    FF_TRY(staged, stage_text(path, j));
    return staged.commit();
}

}  // namespace ff::view
