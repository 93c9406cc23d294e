// The viewer's render thread. It owns everything the renderer touches: its own vk::Context (a device apart from
// the window's, because lavapipe has one queue per device and a 1-second pass in that queue would hold every
// present behind it), the loaded scene and the Renderers made from it. The window thread talks to it through
// requests (a frame, a scene reload, a file to write) and takes back events (frames, scene loads, errors); the
// hand-over is a copy under one mutex, so no Vulkan object is ever shared between the threads.
//
// A new frame request replaces the one waiting. It also cancels a full or refining frame in flight at its next
// pass boundary (Renderer::render's `proceed`); a preview in flight is short and runs to its end, so that a
// continuous drag still shows frames.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "io/image_io.h"
#include "render/settings.h"
#include "scene/geometry.h"
#include "scene/scene.h"

namespace ff::view {

// What a displayed frame is, in the order the viewer refines a view.
enum class Quality { preview, full, refined };
const char* quality_name(Quality q);
// Surface samples per axis of the refining frame (RenderSettings::surface_spp).
constexpr uint32_t refine_surface_spp = 4;

struct FrameRequest {
    uint64_t version = 0;  // the view it shows (the window thread bumps it on every change)
    uint64_t epoch = 0;    // settings and scene generation: a new epoch makes new Renderers
    Quality quality = Quality::full;
    CameraDesc camera;      // at the window's size; a preview divides it by preview_divisor
    uint32_t preview_divisor = 2;
    RenderSettings settings;
};

struct WorkerEvent {
    enum class Kind {
        started,       // the context is up and the first scene is loaded (device, scene fields)
        start_failed,  // no context or no first scene: message; the viewer cannot go on
        scene_loaded,  // a reload replaced the scene (scene fields)
        scene_error,   // a reload failed; the last good scene stays (message)
        frame,         // a frame finished (request, image, stats, times)
        frame_error,   // a frame failed (request, message)
        cancelled,     // a frame was cancelled by a newer request (request, times)
        written,       // a file was written (message: the paths) or not (error: true, message)
    };
    Kind kind = Kind::frame;
    bool error = false;
    std::string message;
    // started / scene_loaded
    std::string device;
    bool has_ray_query = false;
    Scene scene;  // the scene as parsed (camera, lights, ...): no geometry
    Bounds bounds;
    uint64_t triangles = 0;
    uint64_t rss_kib = 0;  // resident memory after a (re)load
    double load_ms = 0.0;
    // frame / frame_error / cancelled
    FrameRequest request;
    FrameImage image;
    FrameStats stats;
    double started_s = 0.0, finished_s = 0.0;  // steady-clock seconds (now_s())
    bool fresh = false;  // a new renderer's first frame: its time includes making it and its shadow buffers
};

double now_s();

class RenderWorker {
public:
    struct Options {
        std::string scene_path;  // empty: the built-in default scene
        bool validation = false, quiet = false;
        // Wakes the window thread (glfwPostEmptyEvent) when an event is posted; called on the worker thread.
        std::function<void()> notify;
    };
    explicit RenderWorker(Options options);  // starts the thread; the first event is started or start_failed
    ~RenderWorker();                         // stop()
    void stop();                             // cancels what is in flight and joins (once)
    RenderWorker(const RenderWorker&) = delete;
    RenderWorker& operator=(const RenderWorker&) = delete;

    void request(const FrameRequest& r);
    void reload();  // reload the scene file (after the window thread saw it change)
    // Writes the last finished full-quality frame of `version` to each path; a `written` event reports it.
    void write(uint64_t version, std::vector<std::string> paths);
    std::deque<WorkerEvent> take_events();
    bool has_events() const;

    // For the panel: what is being rendered now ("" when idle), and since when.
    struct Activity {
        bool busy = false;
        Quality quality = Quality::full;
        std::string pass;        // the pass running now
        uint32_t pass_index = 0; // its place in the frame: 1 for the first
        double since_s = 0.0;
    };
    Activity activity() const;
    // Validation-layer messages on the worker's device (the tests fail on any); final after stop().
    uint32_t validation_messages() const;

private:
    void run();
    class State;  // the thread's own objects (context, scene, renderers): never touched by the window thread

    Options opt_;
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    bool stop_ = false;
    bool reload_ = false;
    std::optional<FrameRequest> pending_;
    std::vector<std::pair<uint64_t, std::vector<std::string>>> writes_;
    std::deque<WorkerEvent> events_;
    Activity activity_;
    FrameRequest in_flight_;
    bool cancel_ = false;  // the frame in flight should stop at its next pass
    std::atomic<uint32_t> validation_messages_{0};
    std::thread thread_;
};

}  // namespace ff::view
