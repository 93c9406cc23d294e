// filiform-view's window thread: input, the panel, the picture on screen and what to ask the render thread
// for next. It never waits for a frame: frames are rendered by a RenderWorker (render_worker.h) on a device of
// their own, and the last one finished is what the window shows, redrawn with the panel at the display's
// rate. A view is refined in steps (Quality): previews while the input moves it, the full frame once the input
// rests for quiet_seconds, then, optionally, a refining frame with supersampled surfaces.
//
// The scripted mode (--frames N, for tests and measurements) feeds the same loop with input: N orbit steps at
// script_input_hz, optionally one more during the full frame that follows (--interrupt), then waits for the
// view to be refined (and for --hold seconds without scene-file changes), and writes --screenshot and --stats.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include "../command_line.h"
#include "controls.h"
#include "display.h"
#include "render_worker.h"
#include "view/orbit_camera.h"
#include "view/swapchain.h"
#include "vk/context.h"

namespace ff::view {

constexpr double quiet_seconds = 0.3;       // input-free time after which the full-quality frame is asked for
constexpr double script_input_hz = 60.0;    // scripted orbit steps per second (a mouse drag's event rate)
constexpr double scene_poll_seconds = 0.25; // how often the scene file's time stamp is looked at
constexpr double ui_redraw_hz = 36.0;       // the panel's redraw rate while frames render
constexpr double preview_target_ms = 60.0;  // previews adapt their resolution to about this time
constexpr uint32_t max_preview_divisor = 4; // down to a quarter of the window's width and height

class Viewer {
public:
    // `ctx` is the window's device (swapchain and panel); the worker makes its own.
    Viewer(CommandLine options, vk::Context& ctx, GLFWwindow* window, VkSurfaceKHR surface);
    ~Viewer();
    Result<void> init();
    int run();  // the interactive loop, or the script with --frames; the process's exit status
    static std::string help_text();  // the mouse and the keys, from the control table

private:
    // Input.
    static Viewer& self(GLFWwindow* w) { return *static_cast<Viewer*>(glfwGetWindowUserPointer(w)); }
    void on_mouse_button(int button, int action, int mods);
    void on_cursor(double x, double y);
    void on_scroll(double dy);
    void on_key(int key, int action, int mods);
    void on_char(unsigned int c);
    void touch();             // the view changed: previews until the input rests
    void settings_changed();  // ... and new renderers
    // The control table, its actions on `v` (which --help's text never calls: it may be null there).
    static std::vector<Control> make_controls(Viewer* v);

    // The loop.
    void handle_events();     // what the render thread finished
    void ask_for_frame();     // the next request, if the view on screen is not yet what it should be
    bool sync_swapchain();    // false while the window has no area
    Result<void> present();   // the picture and the panel
    void draw_panel();
    void poll_scene_file();
    void take_screenshot();
    void set_status(std::string s, bool error = false);
    void update_title();
    bool settled() const;     // the current view is on screen at its final quality, nothing in flight
    Quality final_quality() const;

    // The script (--frames).
    enum class Phase { start, orbit, settle, interrupt, hold, finish, done };
    void script_step();
    Result<void> write_stats(const std::string& path) const;

    CommandLine opt_;
    vk::Context& ctx_;
    GLFWwindow* window_;
    VkSurfaceKHR surface_;
    std::unique_ptr<Swapchain> swapchain_;
    bool swapchain_dirty_ = false;
    int requested_w_ = 0, requested_h_ = 0;
    VkDescriptorPool imgui_pool_ = VK_NULL_HANDLE;
    bool imgui_ready_ = false;
    bool panel_ = true, help_ = false;
    std::vector<Control> controls_;
    std::string help_text_;

    std::unique_ptr<RenderWorker> worker_;
    bool started_ = false;
    std::string device_;
    bool has_ray_query_ = false;
    Scene scene_;  // as parsed (the camera's home), from the worker
    Bounds bounds_;
    uint64_t triangles_ = 0;
    std::filesystem::file_time_type scene_mtime_{};
    double next_poll_ = 0.0, last_scene_change_ = 0.0;

    RenderSettings settings_;
    bool refine_ = true;
    OrbitCamera camera_;
    uint64_t epoch_ = 0;    // settings and scene generation
    uint64_t version_ = 0;  // bumps on every camera, size, settings or scene change
    double last_change_ = -1e9;
    std::optional<std::pair<uint64_t, Quality>> requested_;  // the last request sent
    uint64_t failed_version_ = ~0ull;                        // a frame of this view failed: not asked again
    uint32_t preview_divisor_ = 2;                           // previews at 1/divisor of the window's size

    // On screen, and the last full-quality frame.
    bool have_shown_ = false;
    FrameRequest shown_;
    FrameStats shown_stats_;
    FrameImage shown_image_;
    bool shown_dirty_ = false;  // shown_image_ not yet encoded into display_
    uint64_t last_full_version_ = ~0ull;
    FrameStats last_full_stats_;
    std::vector<uint8_t> display_;
    DisplayEncoder encoder_;
    std::optional<uint64_t> screenshot_version_;  // a screenshot waits for the full frame of this view
    std::string screenshot_base_;

    // Mouse drag.
    enum class Drag { none, orbit, pan } drag_ = Drag::none;
    double mouse_x_ = 0.0, mouse_y_ = 0.0;

    std::string status_, scene_error_;
    bool status_is_error_ = false;
    bool fatal_ = false;  // scripted mode: a frame failed, or the render thread did not start
    std::string fatal_message_;

    // Measurements (--stats): every redraw, input and displayed frame.
    struct Input {
        uint64_t version;
        double t, shown_t = -1.0;
        bool scripted_orbit;
    };
    struct Shown {
        Quality quality;
        uint64_t version;
        uint32_t width, height;
        double started, finished, presented, gpu_ms;
    };
    struct Span {
        Quality quality;
        double started, finished;
        bool cancelled;
    };
    struct Reload {
        bool ok;
        uint64_t rss_kib;
        double load_ms;
    };
    std::vector<double> redraws_, present_ms_, encode_ms_;  // redraw start times; redraw and encoding times
    std::vector<Input> inputs_;
    std::vector<Shown> shown_log_;
    std::vector<Span> spans_;  // frames that ended, cancelled or not
    std::vector<Reload> reloads_;
    bool scripted_input_ = false;
    bool awaiting_present_ = false;  // a frame was taken for the screen; its time is the next present's

    // Script state.
    Phase phase_ = Phase::start;
    uint32_t steps_done_ = 0, interrupt_tries_ = 0;
    double next_step_t_ = 0.0, phase_t_ = 0.0, orbit_t0_ = 0.0, orbit_t1_ = 0.0;
    bool screenshot_written_ = false, screenshot_asked_ = false;
};

}  // namespace ff::view
