#include "render_worker.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>

#include "render/renderer.h"
#include "scene/scene_geometry.h"
#include "vk/context.h"

namespace ff::view {

namespace {

uint64_t resident_kib() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("VmRSS:", 0) == 0) return std::strtoull(line.c_str() + 6, nullptr, 10);
    return 0;
}

}  // namespace

const char* quality_name(Quality q) {
    switch (q) {
        case Quality::preview: return "preview";
        case Quality::full: return "full";
        case Quality::refined: return "refined";
    }
    return "?";
}

double now_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The worker thread's objects. Only RenderWorker::run() and the functions it calls touch them.
class RenderWorker::State {
public:
    std::unique_ptr<vk::Context> ctx;
    Scene scene;
    std::shared_ptr<const GpuScene> gpu;
    uint64_t triangles = 0;
    // Renderers of the current epoch: full and refined by Quality, previews by divisor (the window thread
    // adapts it, and may come back to one).
    uint64_t epoch = ~0ull;
    std::unique_ptr<Renderer> slots[3];
    std::map<uint32_t, std::unique_ptr<Renderer>> previews;
    void drop_renderers() {
        for (auto& r : slots) r.reset();
        previews.clear();
    }
    FrameImage last_full;
    uint64_t last_full_version = ~0ull;
    FrameRequest last_request;  // settings and size for probing a reloaded scene
    bool have_request = false;

    struct Loaded {
        Scene scene;
        std::shared_ptr<const GpuScene> gpu;
        uint64_t triangles = 0;
    };
    Result<Loaded> load(const std::string& path, bool quiet) {
        Loaded out;
        if (path.empty()) {
            out.scene = default_scene();
        } else {
            FF_TRY(parsed, load_scene_file(path));
            for (auto& w : parsed.warnings) std::fprintf(stderr, "filiform-view: warning: %s\n", w.c_str());
            // An animated scene is shown at its first frame.
            out.scene = scene_at_frame(parsed.scene, first_frame(parsed.scene));
        }
        FF_TRY(geometry, load_geometry(out.scene, [&](const std::string& s) {
            if (!quiet) std::fprintf(stderr, "  %s\n", s.c_str());
        }));
        out.triangles = geometry.triangle_count();
        // Ray-query structures whenever the device has them, so that B can switch paths without a re-upload.
        FF_TRY(gpu, upload_scene(*ctx, geometry, ctx->has_ray_query));
        out.gpu = std::make_shared<const GpuScene>(std::move(gpu));
        return out;
    }

    // The renderer for a request: made again when the epoch or the size changed. The preview renders a
    // 1/divisor-size image without hair in the shadow buffers (the two costs that grow with the final frame,
    // not with the interaction) at a coarser level of detail, and the reference with few samples; refining supersamples the surfaces.
    Result<Renderer*> renderer(const FrameRequest& r, bool& fresh) {
        CameraDesc cam = r.camera;
        RenderSettings s = r.settings;
        if (r.quality == Quality::preview) {
            const uint32_t d = std::max(1u, r.preview_divisor);
            cam.width = std::max(1u, (cam.width + d - 1) / d);
            cam.height = std::max(1u, (cam.height + d - 1) / d);
            s.hair_shadows = false;
            s.cache_shadows = true;  // made once per preview renderer, even where full frames remake them
            s.fragment_budget = std::max<uint64_t>(s.fragment_budget / 4, 16ull << 20);
            s.raytrace_spp = std::min(s.raytrace_spp, 4u);  // the reference: a sixteenth of its samples or fewer
            // Coarser level of detail: thinned strands are widened to keep their coverage, so the preview keeps
            // the hair's tone at a fraction of its segments (a 10K-strand head at 320x180: 33K -> 5.6K segments,
            // 101 -> 52 ms).
            s.lod = true;
            s.lod_px = std::max(s.lod_px * 4.0f, 1.0f);
        } else if (r.quality == Quality::refined) {
            s.surface_spp = std::max(s.surface_spp, refine_surface_spp);
        }
        if (r.epoch != epoch) {  // new settings or a new scene: every renderer is stale
            drop_renderers();
            epoch = r.epoch;
        }
        auto& rr = r.quality == Quality::preview ? previews[std::max(1u, r.preview_divisor)] : slots[int(r.quality)];
        if (!rr || rr->scene().camera.width != cam.width || rr->scene().camera.height != cam.height) {
            rr.reset();  // free the old one's buffers first: two full-size pools may not fit
            Scene sc = scene;
            sc.camera = cam;
            FF_TRY(created, Renderer::create(*ctx, sc, gpu, s));
            rr = std::move(created);
            fresh = true;
        }
        rr->set_camera(cam);
        return rr.get();
    }
};

RenderWorker::RenderWorker(Options options) : opt_(std::move(options)) {
    thread_ = std::thread([this] { run(); });
}

RenderWorker::~RenderWorker() { stop(); }

void RenderWorker::stop() {
    if (!thread_.joinable()) return;
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
        cancel_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

void RenderWorker::request(const FrameRequest& r) {
    {
        std::lock_guard lock(mutex_);
        pending_ = r;
        // A full or refining frame of another view (or of other settings) is cancelled; a preview runs out.
        if (activity_.busy && (in_flight_.version != r.version || in_flight_.epoch != r.epoch ||
                               in_flight_.quality != r.quality)) {
            if (in_flight_.quality != Quality::preview || in_flight_.epoch != r.epoch) cancel_ = true;
        }
    }
    wake_.notify_all();
}

void RenderWorker::reload() {
    {
        std::lock_guard lock(mutex_);
        reload_ = true;
        if (activity_.busy) cancel_ = true;
    }
    wake_.notify_all();
}

void RenderWorker::write(uint64_t version, std::vector<std::string> paths) {
    {
        std::lock_guard lock(mutex_);
        writes_.emplace_back(version, std::move(paths));
    }
    wake_.notify_all();
}

std::deque<WorkerEvent> RenderWorker::take_events() {
    std::lock_guard lock(mutex_);
    return std::exchange(events_, {});
}

bool RenderWorker::has_events() const {
    std::lock_guard lock(mutex_);
    return !events_.empty();
}

RenderWorker::Activity RenderWorker::activity() const {
    std::lock_guard lock(mutex_);
    return activity_;
}

uint32_t RenderWorker::validation_messages() const { return validation_messages_.load(); }

void RenderWorker::run() {
    // Below the window thread: on a CPU device the renderer's passes would otherwise take both cores from the
    // panel. Lavapipe's own threads, made by the device below, inherit this.
    setpriority(PRIO_PROCESS, pid_t(syscall(SYS_gettid)), 5);

    State st;
    auto post = [&](WorkerEvent e) {
        {
            std::lock_guard lock(mutex_);
            events_.push_back(std::move(e));
        }
        if (opt_.notify) opt_.notify();
    };
    auto fail_start = [&](const std::string& m) {
        WorkerEvent e;
        e.kind = WorkerEvent::Kind::start_failed;
        e.error = true;
        e.message = m;
        post(std::move(e));
    };

    vk::ContextOptions copts;
    copts.validation = opt_.validation;
    // A long-lived process: huge pages' first touches are paid once, and over a storm of reloads the resident
    // memory grew by 1 MiB with them against 20-41 MiB without (Viewer.HotReloadStormEndsOnTheLastGoodScene).
    copts.huge_pages = true;
    auto ctx = vk::Context::create(copts);
    if (!ctx) return fail_start(ctx.error().message);
    st.ctx = std::move(*ctx);
    const double t_load = now_s();
    auto first = st.load(opt_.scene_path, opt_.quiet);
    if (!first) return fail_start(first.error().message);
    st.scene = std::move(first->scene);
    st.gpu = std::move(first->gpu);
    st.triangles = first->triangles;
    auto scene_event = [&](WorkerEvent::Kind kind, double t0) {
        WorkerEvent e;
        e.kind = kind;
        e.device = st.ctx->device_name;
        e.has_ray_query = st.ctx->has_ray_query;
        e.scene = st.scene;
        e.bounds = st.gpu->bounds;
        e.triangles = st.triangles;
        e.rss_kib = resident_kib();
        e.load_ms = (now_s() - t0) * 1e3;
        return e;
    };
    post(scene_event(WorkerEvent::Kind::started, t_load));

    for (;;) {
        bool reload = false;
        std::vector<std::pair<uint64_t, std::vector<std::string>>> writes;
        std::optional<FrameRequest> frame;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [&] { return stop_ || reload_ || !writes_.empty() || pending_; });
            if (stop_) break;
            // A reload first (frames of the old scene are stale), then files, then the newest frame.
            if (reload_) reload = std::exchange(reload_, false);
            else if (!writes_.empty()) writes = std::exchange(writes_, {});
            else {
                frame = std::exchange(pending_, std::nullopt);
                in_flight_ = *frame;
                cancel_ = false;
                activity_ = {true, frame->quality, "", 0, now_s()};
            }
        }
        if (reload) {
            const double t0 = now_s();
            auto loaded = st.load(opt_.scene_path, opt_.quiet);
            if (loaded) {
                // Renderer creation also validates (light count, image limits): try it before giving up the old
                // scene, at the size and settings of the last request.
                Scene probe = loaded->scene;
                RenderSettings s;
                if (st.have_request) {
                    probe.camera.width = st.last_request.camera.width;
                    probe.camera.height = st.last_request.camera.height;
                    s = st.last_request.settings;
                }
                auto r = Renderer::create(*st.ctx, probe, loaded->gpu, s);
                if (!r) loaded = std::unexpected(r.error());
            }
            if (!loaded) {
                WorkerEvent e = scene_event(WorkerEvent::Kind::scene_error, t0);
                e.error = true;
                e.message = loaded.error().message;
                post(std::move(e));
                continue;
            }
            st.drop_renderers();
            st.last_full_version = ~0ull;
            st.scene = std::move(loaded->scene);
            st.gpu = std::move(loaded->gpu);
            st.triangles = loaded->triangles;
            post(scene_event(WorkerEvent::Kind::scene_loaded, t0));
            continue;
        }
        for (auto& [version, paths] : writes) {
            WorkerEvent e;
            e.kind = WorkerEvent::Kind::written;
            if (version != st.last_full_version) {
                e.error = true;
                e.message = "no full-quality frame of the view to write";
            }
            for (size_t i = 0; i < paths.size() && !e.error; ++i) {
                auto ok = write_frame(paths[i], st.last_full);
                if (!ok) {
                    e.error = true;
                    e.message = ok.error().message;
                } else {
                    e.message += (i ? " and " : "") + paths[i];
                }
            }
            post(std::move(e));
        }
        if (!frame) continue;

        WorkerEvent e;
        e.request = *frame;
        e.started_s = now_s();
        st.last_request = *frame;
        st.have_request = true;
        auto proceed = [&](const char* pass) {
            std::lock_guard lock(mutex_);
            activity_.pass = pass;
            ++activity_.pass_index;
            return !cancel_ && !stop_;
        };
        Result<FrameImage> image = [&]() -> Result<FrameImage> {
            FF_TRY(r, st.renderer(*frame, e.fresh));
            return r->render(&e.stats, {}, proceed);
        }();
        e.finished_s = now_s();
        validation_messages_ = st.ctx->validation_messages();
        {
            std::lock_guard lock(mutex_);
            activity_ = {};
        }
        if (!image) {
            e.kind = image.error().cancelled ? WorkerEvent::Kind::cancelled : WorkerEvent::Kind::frame_error;
            e.error = !image.error().cancelled;
            e.message = image.error().message;
        } else {
            e.kind = WorkerEvent::Kind::frame;
            if (frame->quality == Quality::full) {
                st.last_full = *image;
                st.last_full_version = frame->version;
            }
            e.image = std::move(*image);
        }
        post(std::move(e));
    }
    // Renderers and the scene go before the context that made them.
    st.drop_renderers();
    st.gpu.reset();
    validation_messages_ = st.ctx ? st.ctx->validation_messages() : 0;
}

}  // namespace ff::view
