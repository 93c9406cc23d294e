#include "viewer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>

#include "io/output_file.h"

namespace ff::view {

namespace {

const char* mouse_help = "mouse: left drag orbit, middle drag or shift+left drag pan, wheel zoom\n";

std::string timestamp_name() {
    std::time_t t = std::time(nullptr);
    std::tm tm{};
    localtime_r(&t, &tm);
    char buf[64];
    std::strftime(buf, sizeof buf, "filiform-%Y%m%d-%H%M%S", &tm);
    return buf;
}

void check_imgui_vk(VkResult r) {
    if (r != VK_SUCCESS) abort_check("ImGui Vulkan backend", __FILE__, __LINE__, vk::result_name(r));
}

bool same_camera(const CameraDesc& a, const CameraDesc& b) {
    return a.eye == b.eye && a.target == b.target && a.up == b.up && a.fov_y_deg == b.fov_y_deg &&
           a.width == b.width && a.height == b.height;
}

}  // namespace

Viewer::Viewer(CommandLine options, vk::Context& ctx, GLFWwindow* window, VkSurfaceKHR surface)
    : opt_(std::move(options)), ctx_(ctx), window_(window), surface_(surface), settings_(opt_.settings),
      refine_(opt_.refine) {
    controls_ = make_controls(this);
    help_text_ = keys_help(controls_, mouse_help);
    // Each key does one thing: a key in two rows would run only the first.
    std::vector<int> keys;
    for (const Control& c : controls_) {
        keys.insert(keys.end(), c.keys.begin(), c.keys.end());
        keys.insert(keys.end(), c.keys_back.begin(), c.keys_back.end());
    }
    std::sort(keys.begin(), keys.end());
    FF_CHECK(std::adjacent_find(keys.begin(), keys.end()) == keys.end());
}

Viewer::~Viewer() {
    worker_.reset();  // joins the render thread (its device is its own)
    vkDeviceWaitIdle(ctx_.device);
    if (imgui_ready_) {
        ImGui_ImplVulkan_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
    if (imgui_pool_) vkDestroyDescriptorPool(ctx_.device, imgui_pool_, nullptr);
    swapchain_.reset();
}

Result<void> Viewer::init() {
    glfwSetWindowUserPointer(window_, this);
    // Installed before ImGui's, which then chains to them (imgui_impl_glfw, install_callbacks).
    glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int b, int a, int m) { self(w).on_mouse_button(b, a, m); });
    glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double x, double y) { self(w).on_cursor(x, y); });
    glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double dy) { self(w).on_scroll(dy); });
    glfwSetKeyCallback(window_, [](GLFWwindow* w, int k, int, int a, int m) { self(w).on_key(k, a, m); });
    glfwSetCharCallback(window_, [](GLFWwindow* w, unsigned int c) { self(w).on_char(c); });

    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    requested_w_ = w;
    requested_h_ = h;
    FF_TRY(sc, Swapchain::create(ctx_, surface_, {uint32_t(std::max(w, 1)), uint32_t(std::max(h, 1))}));
    swapchain_ = std::move(sc);

    // Dear ImGui 1.86's Vulkan backend draws into our render pass; it needs a descriptor pool for
    // its one font-texture set and a one-shot command buffer to upload the font.
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in the working folder
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForVulkan(window_, true);
    VkDescriptorPoolSize pool_size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4};
    VkDescriptorPoolCreateInfo dpi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpi.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    dpi.maxSets = 4;
    dpi.poolSizeCount = 1;
    dpi.pPoolSizes = &pool_size;
    FF_VK(vkCreateDescriptorPool(ctx_.device, &dpi, nullptr, &imgui_pool_));
    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = ctx_.instance;
    info.PhysicalDevice = ctx_.physical;
    info.Device = ctx_.device;
    info.QueueFamily = ctx_.queue_family;
    info.Queue = ctx_.queue;
    info.DescriptorPool = imgui_pool_;
    info.MinImageCount = swapchain_->min_image_count();
    info.ImageCount = std::max(swapchain_->image_count(), swapchain_->min_image_count());
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.CheckVkResultFn = check_imgui_vk;
    if (!ImGui_ImplVulkan_Init(&info, swapchain_->render_pass()))
        return fail("imgui: the Vulkan backend did not start");
    ctx_.run([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
    imgui_ready_ = true;

    if (!opt_.scene_path.empty()) {
        std::error_code ec;
        scene_mtime_ = std::filesystem::last_write_time(opt_.scene_path, ec);
    }
    RenderWorker::Options wopt;
    wopt.scene_path = opt_.scene_path;
    wopt.validation = opt_.validation;
    wopt.quiet = opt_.quiet;
    wopt.notify = [] { glfwPostEmptyEvent(); };
    worker_ = std::make_unique<RenderWorker>(std::move(wopt));
    if (!opt_.quiet && !opt_.frames) std::fputs(help_text_.c_str(), stderr);
    return {};
}

// ---- controls -------------------------------------------------------------------------------------------

std::vector<Control> Viewer::make_controls(Viewer* v) {
    using K = Control::Kind;
    std::vector<Control> t;
    auto toggle = [&](std::string label, std::string names, int key, std::function<bool()> get,
                      std::function<void(bool)> set, bool same_line = false) {
        Control c;
        c.kind = K::toggle;
        c.label = std::move(label);
        c.key_names = std::move(names);
        c.keys = {key};
        c.get = std::move(get);
        c.set = std::move(set);
        c.same_line = same_line;
        t.push_back(std::move(c));
        return &t.back();
    };
    auto setting = [&](std::string label, std::string names, int key, bool RenderSettings::*field,
                       bool same_line = false) {
        toggle(std::move(label), std::move(names), key, [v, field] { return v->settings_.*field; },
               [v, field](bool on) {
                   v->settings_.*field = on;
                   v->settings_changed();
               },
               same_line);
    };
    auto choice = [&](std::string label, std::string names, std::vector<int> keys, std::vector<int> back,
                      uint32_t RenderSettings::*field, std::vector<uint32_t> choices) {
        Control c;
        c.kind = K::choice;
        c.label = std::move(label);
        c.key_names = std::move(names);
        c.keys = std::move(keys);
        c.keys_back = std::move(back);
        c.repeats = !c.keys_back.empty();
        c.choices = std::move(choices);
        c.value = [v, field] { return v->settings_.*field; };
        c.choose = [v, field](uint32_t x) {
            v->settings_.*field = x;
            v->settings_changed();
        };
        t.push_back(std::move(c));
    };
    auto action = [&](std::string label, std::string names, std::vector<int> keys, std::function<void()> act,
                      bool same_line = false, bool in_panel = true, bool repeats = false) {
        Control c;
        c.kind = K::action;
        c.label = std::move(label);
        c.key_names = std::move(names);
        c.keys = std::move(keys);
        c.act = std::move(act);
        c.same_line = same_line;
        c.in_panel = in_panel;
        c.repeats = repeats;
        t.push_back(std::move(c));
    };

    Control* rq = toggle(
        "ray queries for surfaces", "B", GLFW_KEY_B,
        [v] { return v->have_shown_ ? v->shown_stats_.surface_path == "rayquery" : v->settings_.surfaces == SurfacePath::rayquery; },
        [v](bool on) {
            v->settings_.surfaces = on ? SurfacePath::rayquery : SurfacePath::bvh;
            v->settings_changed();
        });
    rq->enabled = [v] { return v->has_ray_query_; };
    rq->why_disabled = [v] { return "surfaces: " + v->device_ + " has no ray queries; staying on the BVH path"; };
    setting("hair", "H", GLFW_KEY_H, &RenderSettings::hair);
    setting("hair shadows", "S", GLFW_KEY_S, &RenderSettings::hair_shadows, true);
    toggle("deep opacity", "D", GLFW_KEY_D, [v] { return v->settings_.hair_shadow_mode == HairShadowMode::dom; },
           [v](bool on) {
               v->settings_.hair_shadow_mode = on ? HairShadowMode::dom : HairShadowMode::binary;
               v->settings_changed();
           });
    setting("level of detail", "L", GLFW_KEY_L, &RenderSettings::lod, true);
    toggle("refine after the full frame", "G", GLFW_KEY_G, [v] { return v->refine_; },
           [v](bool on) { v->refine_ = on; });
    choice("shadow res", "[ ]", {GLFW_KEY_RIGHT_BRACKET}, {GLFW_KEY_LEFT_BRACKET}, &RenderSettings::shadow_res,
           {256, 512, 1024, 2048, 4096});
    choice("PCF", "P", {GLFW_KEY_P}, {}, &RenderSettings::pcf, {1, 3, 5, 7});
    choice("per-pixel limit", "K", {GLFW_KEY_K}, {}, &RenderSettings::max_per_pixel, {8, 16, 32, 64});
    action("reset", "R", {GLFW_KEY_R}, [v] {
        v->camera_.reset();
        v->touch();
    }, false, true, true);
    action("frame", "F", {GLFW_KEY_F}, [v] {
        if (!v->started_) return;
        VkExtent2D e = v->swapchain_->extent();
        v->camera_.frame(v->bounds_, float(e.width) / float(std::max(e.height, 1u)));
        v->touch();
    }, true, true, true);
    action("screenshot", "F12 or C", {GLFW_KEY_F12, GLFW_KEY_C}, [v] { v->take_screenshot(); }, true);
    action("panel on/off", "Tab", {GLFW_KEY_TAB}, [v] { v->panel_ = !v->panel_; }, false, false);
    action("this help", "? or F1", {GLFW_KEY_F1}, [v] {
        v->help_ = !v->help_;
        v->panel_ = true;
        std::fputs(v->help_text_.c_str(), stderr);
    }, false, false);
    action("quit", "Esc", {GLFW_KEY_ESCAPE}, [v] { glfwSetWindowShouldClose(v->window_, GLFW_TRUE); }, false, false);
    return t;
}

std::string Viewer::help_text() { return keys_help(make_controls(nullptr), mouse_help); }

// ---- input ----------------------------------------------------------------------------------------------

void Viewer::touch() {
    ++version_;
    last_change_ = now_s();
    inputs_.push_back({version_, last_change_, -1.0, scripted_input_});
}

void Viewer::settings_changed() {
    ++epoch_;
    touch();
}

void Viewer::on_mouse_button(int button, int action, int mods) {
    if (action == GLFW_RELEASE) {
        drag_ = Drag::none;
        return;
    }
    if (imgui_ready_ && ImGui::GetIO().WantCaptureMouse) return;
    glfwGetCursorPos(window_, &mouse_x_, &mouse_y_);
    if (button == GLFW_MOUSE_BUTTON_LEFT) drag_ = (mods & GLFW_MOD_SHIFT) ? Drag::pan : Drag::orbit;
    else if (button == GLFW_MOUSE_BUTTON_MIDDLE) drag_ = Drag::pan;
}

void Viewer::on_cursor(double x, double y) {
    double dx = x - mouse_x_, dy = y - mouse_y_;
    mouse_x_ = x;
    mouse_y_ = y;
    if (drag_ == Drag::none || (dx == 0.0 && dy == 0.0)) return;
    if (drag_ == Drag::orbit) {
        // Dragging right turns the scene right (the eye goes left); dragging down lifts the eye.
        camera_.orbit(float(-dx) * 0.4f, float(dy) * 0.4f);
    } else {
        // Cursor positions are in window coordinates; pan expects pixels of a viewport that tall.
        int wh = 0, ww = 0;
        glfwGetWindowSize(window_, &ww, &wh);
        camera_.pan(float(dx), float(dy), uint32_t(std::max(wh, 1)));
    }
    touch();
}

void Viewer::on_scroll(double dy) {
    if (imgui_ready_ && ImGui::GetIO().WantCaptureMouse) return;
    camera_.dolly(float(dy));
    touch();
}

void Viewer::on_key(int key, int action, int) {
    if (action == GLFW_RELEASE) return;
    if (imgui_ready_ && ImGui::GetIO().WantCaptureKeyboard) return;
    press_key(controls_, key, action == GLFW_REPEAT, [this](const std::string& m) { set_status(m); });
}

void Viewer::on_char(unsigned int c) {
    if (imgui_ready_ && ImGui::GetIO().WantCaptureKeyboard) return;
    if (c == '?') press_key(controls_, GLFW_KEY_F1, false, {});
}

void Viewer::set_status(std::string s, bool error) {
    status_ = std::move(s);
    status_is_error_ = error;
    std::fprintf(stderr, "filiform-view: %s%s\n", error ? "error: " : "", status_.c_str());
    update_title();
}

// ---- the loop -------------------------------------------------------------------------------------------

Quality Viewer::final_quality() const {
    const bool refines = refine_ && settings_.method != Method::raytrace && settings_.surface_spp < refine_surface_spp;
    return refines ? Quality::refined : Quality::full;
}

bool Viewer::settled() const {
    if (!started_ || worker_->activity().busy) return false;
    if (failed_version_ == version_) return true;
    return have_shown_ && shown_.version == version_ && shown_.quality == final_quality() && !awaiting_present_;
}

void Viewer::handle_events() {
    for (WorkerEvent& e : worker_->take_events()) {
        using Kind = WorkerEvent::Kind;
        switch (e.kind) {
            case Kind::started:
            case Kind::scene_loaded: {
                const bool first = e.kind == Kind::started;
                device_ = e.device;
                has_ray_query_ = e.has_ray_query;
                const bool new_camera = first || !same_camera(e.scene.camera, scene_.camera);
                scene_ = std::move(e.scene);
                bounds_ = e.bounds;
                triangles_ = e.triangles;
                if (new_camera) camera_.set_home(scene_.camera);
                started_ = true;
                if (!first) {
                    reloads_.push_back({true, e.rss_kib, e.load_ms});
                    scene_error_.clear();
                    set_status("reloaded " + opt_.scene_path);
                } else if (!opt_.quiet) {
                    std::fprintf(stderr, "device: %s, ray queries %s; scene loaded in %.0f ms\n", device_.c_str(),
                                 has_ray_query_ ? "available" : "not available", e.load_ms);
                }
                settings_changed();
                break;
            }
            case Kind::start_failed:
                fatal_ = true;
                fatal_message_ = e.message;
                glfwSetWindowShouldClose(window_, GLFW_TRUE);
                break;
            case Kind::scene_error:
                reloads_.push_back({false, e.rss_kib, e.load_ms});
                scene_error_ = e.message;
                set_status("scene not reloaded, keeping the last good one: " + e.message, true);
                break;
            case Kind::frame_error:
                spans_.push_back({e.request.quality, e.started_s, e.finished_s, false});
                failed_version_ = e.request.version;
                if (opt_.frames) {  // the script ends with the error (one line, at exit)
                    fatal_ = true;
                    fatal_message_ = e.message;
                } else {
                    set_status(e.message, true);
                }
                break;
            case Kind::cancelled:
                spans_.push_back({e.request.quality, e.started_s, e.finished_s, true});
                // Cancelled by a reload rather than by a newer request: ask for it again.
                if (requested_ && requested_->first == e.request.version && requested_->second == e.request.quality)
                    requested_.reset();
                break;
            case Kind::written:
                if (opt_.frames) {
                    screenshot_written_ = true;
                    fatal_ = e.error;
                    fatal_message_ = e.message;
                }
                if (!opt_.frames || !e.error) set_status(e.error ? e.message : "wrote " + e.message, e.error);
                break;
            case Kind::frame: {
                spans_.push_back({e.request.quality, e.started_s, e.finished_s, false});
                const FrameRequest& r = e.request;
                if (r.quality == Quality::full) {
                    last_full_version_ = r.version;
                    last_full_stats_ = e.stats;
                    update_title();
                    if (!opt_.quiet) {
                        std::string line = "frame " + std::to_string(e.stats.width) + "x" +
                                           std::to_string(e.stats.height) + " " + e.stats.surface_path + ":";
                        char buf[64];
                        for (auto& [name, ms] : e.stats.passes) {
                            std::snprintf(buf, sizeof buf, " %s %.1f", name.c_str(), ms);
                            line += buf;
                        }
                        std::snprintf(buf, sizeof buf, "; GPU %.1f ms, wall %.1f ms", e.stats.gpu_ms, e.stats.wall_ms);
                        std::fprintf(stderr, "%s%s\n", line.c_str(), buf);
                    }
                    if (screenshot_version_ && *screenshot_version_ <= r.version) {  // or of the view moved to
                        worker_->write(r.version, {screenshot_base_ + ".png", screenshot_base_ + ".exr"});
                        screenshot_version_.reset();
                    }
                }
                // Newer views replace older ones, and a view's better frame its worse one. A full or refining
                // frame of a view that the input has left since (it finished in the pass that a cancel came
                // too late for) is not shown: the next frame on screen is one that reflects the input.
                const bool better = !have_shown_ || r.version > shown_.version ||
                                    (r.version == shown_.version && r.quality >= shown_.quality);
                if (!better || (r.quality != Quality::preview && r.version != version_)) break;
                have_shown_ = true;
                shown_ = r;
                shown_stats_ = e.stats;
                shown_image_ = std::move(e.image);
                shown_dirty_ = true;
                awaiting_present_ = true;
                shown_log_.push_back({r.quality, r.version, shown_stats_.width, shown_stats_.height, e.started_s,
                                      e.finished_s, -1.0, shown_stats_.gpu_ms});
                if (r.quality == Quality::preview && r.preview_divisor == preview_divisor_ && !e.fresh) {
                    // The preview's resolution follows its time: a frame within preview_target_ms keeps up with
                    // a drag (10 frames a second with the wait for the frame before), one far faster can be
                    // sharper.
                    const double ms = (e.finished_s - e.started_s) * 1e3;
                    if (ms > preview_target_ms * 1.25 && preview_divisor_ < max_preview_divisor) ++preview_divisor_;
                    else if (ms < preview_target_ms * 0.4 && preview_divisor_ > 2) --preview_divisor_;
                }
                break;
            }
        }
    }
}

void Viewer::ask_for_frame() {
    if (!started_ || failed_version_ == version_) return;
    const bool moving = now_s() - last_change_ < quiet_seconds;
    Quality want;
    if (moving) {
        if (have_shown_ && shown_.version == version_) return;
        want = Quality::preview;
    } else if (!have_shown_ || shown_.version != version_ || shown_.quality < Quality::full) {
        want = Quality::full;
    } else if (shown_.quality < final_quality()) {
        want = final_quality();
    } else {
        return;
    }
    if (requested_ && requested_->first == version_ && requested_->second == want) return;
    // While the worker is on a preview, the newest request waits for it (and replaces older waiting ones).
    FrameRequest r;
    r.version = version_;
    r.epoch = epoch_;
    r.quality = want;
    VkExtent2D e = swapchain_->extent();
    r.camera = camera_.camera(e.width, e.height);
    r.settings = settings_;
    r.preview_divisor = preview_divisor_;
    worker_->request(r);
    requested_ = {version_, want};
}

bool Viewer::sync_swapchain() {
    // Some window systems keep reporting the old size while iconified; nothing is visible either way.
    if (glfwGetWindowAttrib(window_, GLFW_ICONIFIED)) return false;
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    if (w <= 0 || h <= 0) return false;
    if (swapchain_dirty_ || w != requested_w_ || h != requested_h_) {
        auto ok = swapchain_->recreate({uint32_t(w), uint32_t(h)});
        if (!ok) {
            // A window shrinking to nothing between the size query and the swapchain: wait for it.
            swapchain_dirty_ = true;
            return false;
        }
        const bool resized = w != requested_w_ || h != requested_h_;
        swapchain_dirty_ = false;
        requested_w_ = w;
        requested_h_ = h;
        if (imgui_ready_) ImGui_ImplVulkan_SetMinImageCount(swapchain_->min_image_count());
        if (resized) touch();
        shown_dirty_ = true;  // until the next frame arrives, the last one stretched to the new size
    }
    return true;
}

Result<void> Viewer::present() {
    const double p0 = now_s();
    VkExtent2D e = swapchain_->extent();
    if (shown_dirty_ || display_.size() != size_t(e.width) * e.height * 4) {
        const double e0 = now_s();
        encoder_.encode(shown_image_, e.width, e.height, swapchain_->bgra(), display_);
        encode_ms_.push_back((now_s() - e0) * 1e3);
        shown_dirty_ = false;
    }
    draw_panel();
    ImDrawData* draw = ImGui::GetDrawData();
    auto status = swapchain_->present(display_.data(), [&](VkCommandBuffer cmd) {
        if (draw && draw->CmdListsCount > 0) ImGui_ImplVulkan_RenderDrawData(draw, cmd);
    });
    if (!status) return std::unexpected(status.error());
    if (*status == Swapchain::Status::out_of_date) swapchain_dirty_ = true;
    const double t = now_s();
    redraws_.push_back(p0);
    present_ms_.push_back((t - p0) * 1e3);
    if (awaiting_present_) {
        awaiting_present_ = false;
        if (!shown_log_.empty()) shown_log_.back().presented = t;
        for (Input& in : inputs_)
            if (in.shown_t < 0.0 && in.version <= shown_.version) in.shown_t = t;
    }
    return {};
}

void Viewer::take_screenshot() {
    // The frame on screen may be a preview, or older than the view: the full frame of the view is written,
    // by the render thread, once it exists.
    screenshot_base_ = timestamp_name();
    if (last_full_version_ == version_) {
        worker_->write(version_, {screenshot_base_ + ".png", screenshot_base_ + ".exr"});
    } else {
        screenshot_version_ = version_;
        set_status("screenshot: waiting for the full frame");
    }
}

void Viewer::poll_scene_file() {
    if (opt_.scene_path.empty() || now_s() < next_poll_) return;
    next_poll_ = now_s() + scene_poll_seconds;
    std::error_code ec;
    auto mtime = std::filesystem::last_write_time(opt_.scene_path, ec);
    if (ec || mtime == scene_mtime_) return;  // a file briefly missing while an editor saves is not a change
    scene_mtime_ = mtime;
    last_scene_change_ = now_s();
    if (!opt_.quiet) std::fprintf(stderr, "filiform-view: %s changed, reloading\n", opt_.scene_path.c_str());
    worker_->reload();
}

int Viewer::run() {
    const double t_start = now_s();
    phase_t_ = t_start;
    while (!glfwWindowShouldClose(window_) && phase_ != Phase::done) {
        // A new frame is shown at once; otherwise the picture and panel are redrawn at ui_redraw_hz while
        // something changes or renders (60 Hz while the panel itself is handled), and only for input and the
        // file poll when idle. Input events wake the loop far more often than that, and on a CPU device every
        // redraw takes time from the renderer.
        const RenderWorker::Activity act = worker_->activity();
        const bool moving = now_s() - last_change_ < quiet_seconds;
        const bool active = opt_.frames || act.busy || moving || awaiting_present_ || !started_;
        const bool panel_input = imgui_ready_ && (ImGui::GetIO().WantCaptureMouse || ImGui::GetIO().WantTextInput);
        const double interval = active ? 1.0 / (panel_input ? 60.0 : ui_redraw_hz) : scene_poll_seconds;
        const double due = redraws_.empty() ? 0.0 : redraws_.back() + interval;
        glfwWaitEventsTimeout(std::max(due - now_s(), 0.001));
        handle_events();
        if (fatal_) break;
        if (opt_.frames) script_step();
        poll_scene_file();
        if (!sync_swapchain()) continue;  // minimized: nothing to draw into
        ask_for_frame();
        if (!awaiting_present_ && now_s() < due) continue;
        auto presented = present();
        if (!presented) {
            std::fprintf(stderr, "filiform-view: error: %s\n", presented.error().message.c_str());
            return 1;
        }
    }
    int status = 0;
    if (fatal_) {
        std::fprintf(stderr, "filiform-view: error: %s\n", fatal_message_.c_str());
        status = 1;
    }
    if (!opt_.stats_path.empty() && opt_.frames && status == 0) {
        auto ok = write_stats(opt_.stats_path);
        if (!ok) {
            std::fprintf(stderr, "filiform-view: error: %s\n", ok.error().message.c_str());
            status = 1;
        }
    }
    worker_->stop();
    const uint32_t all = ctx_.validation_messages() + worker_->validation_messages();
    if (status == 0 && all > 0) {
        std::fprintf(stderr, "filiform-view: %u validation message(s)\n", all);
        status = 3;
    }
    return status;
}

}  // namespace ff::view
