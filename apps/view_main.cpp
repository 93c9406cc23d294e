// filiform-view: the interactive viewer. One window, one vk::Context, one Renderer at the window's
// size (plus a quarter-pixel preview Renderer while the view moves), both made from one uploaded
// GpuScene. Frames are shown by copying the renderer's read-back picture into the swapchain and
// drawing the ImGui panel over it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>

#include "core/text.h"
#include "io/image_io.h"
#include "command_line.h"
#include "render/renderer.h"
#include "scene/scene_geometry.h"
#include "view/orbit_camera.h"
#include "view/swapchain.h"
#include "vk/context.h"

using namespace ff;

namespace {

const char* keys_help =
    "mouse: left drag orbit, middle drag or shift+left drag pan, wheel zoom\n"
    "R reset to the scene camera     F frame the scene bounds\n"
    "B surfaces bvh/rayquery         H hair on/off          S hair shadows on/off\n"
    "D hair shadows binary/dom       L level of detail on/off\n"
    "[ ] shadow resolution / and x2 (256..4096)              P PCF size 1,3,5,7\n"
    "K per-pixel limit 8,16,32,64    F12 or C screenshot    Tab panel on/off\n"
    "? this help                     Esc quit\n";

constexpr double quiet_seconds = 0.3;  // input-free time after which the full-quality frame is rendered

double now_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Linear -> 8-bit sRGB by table: the display conversion runs on every shown frame, and a pow per
// channel would cost more than a preview frame's strand pass on small windows.
class SrgbTable {
public:
    SrgbTable() {
        for (int i = 0; i <= steps; ++i)
            table_[i] = uint8_t(std::lround(std::clamp(srgb_encode(float(i) / steps), 0.0f, 1.0f) * 255.0f));
    }
    uint8_t operator()(float v) const {
        if (!(v > 0.0f)) return 0;  // also NaN
        return v >= 1.0f ? 255 : table_[int(v * steps + 0.5f)];
    }

private:
    static constexpr int steps = 16384;
    uint8_t table_[steps + 1];
};

using Options = CommandLine;  // the viewer reads scene_path, settings, quiet, validation and the scripted mode

struct LoadedScene {
    Scene scene;
    std::shared_ptr<const GpuScene> gpu;
    uint64_t triangles = 0;
};

Result<LoadedScene> load_scene(vk::Context& ctx, const std::string& path, bool quiet) {
    LoadedScene out;
    if (path.empty()) {
        out.scene = default_scene();
    } else {
        FF_TRY(parsed, load_scene_file(path));
        for (auto& w : parsed.warnings) std::fprintf(stderr, "filiform-view: warning: %s\n", w.c_str());
        out.scene = std::move(parsed.scene);
    }
    FF_TRY(geometry, load_geometry(out.scene, [&](const std::string& s) {
        if (!quiet) std::fprintf(stderr, "  %s\n", s.c_str());
    }));
    out.triangles = geometry.triangle_count();
    // Ray-query structures whenever the device has them, so that B can switch paths without a re-upload.
    FF_TRY(gpu, upload_scene(ctx, geometry, ctx.has_ray_query));
    out.gpu = std::make_shared<const GpuScene>(std::move(gpu));
    return out;
}

bool same_camera(const CameraDesc& a, const CameraDesc& b) {
    return a.eye == b.eye && a.target == b.target && a.up == b.up && a.fov_y_deg == b.fov_y_deg &&
           a.width == b.width && a.height == b.height;
}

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

class Viewer {
public:
    Viewer(Options options, vk::Context& ctx, GLFWwindow* window, VkSurfaceKHR surface)
        : opt_(std::move(options)), ctx_(ctx), window_(window), surface_(surface), settings_(opt_.settings) {}
    ~Viewer();

    Result<void> init(LoadedScene scene);
    int run_interactive();
    int run_scripted();

private:
    enum class Quality { preview, full };

    // Input.
    static Viewer& self(GLFWwindow* w) { return *static_cast<Viewer*>(glfwGetWindowUserPointer(w)); }
    void on_mouse_button(int button, int action, int mods);
    void on_cursor(double x, double y);
    void on_scroll(double dy);
    void on_key(int key, int action, int mods);
    void on_char(unsigned int c);
    void touch() {  // the view changed: show previews until input stops
        ++view_version_;
        last_change_ = now_s();
    }
    void settings_changed() {
        ++epoch_;
        touch();
    }

    // Frames.
    bool sync_swapchain();  // false while the window has no area
    Result<Renderer*> renderer(Quality q);
    Result<void> render(Quality q);
    void show(const FrameImage& image);
    void draw_panel();
    Result<void> present();
    void update_title();
    void report_full(const FrameStats& s);
    void take_screenshot();
    void poll_scene_file();
    void set_status(std::string s, bool error = false);

    Options opt_;
    vk::Context& ctx_;
    GLFWwindow* window_;
    VkSurfaceKHR surface_;
    std::unique_ptr<Swapchain> swapchain_;
    bool swapchain_dirty_ = false;
    int requested_w_ = 0, requested_h_ = 0;
    VkDescriptorPool imgui_pool_ = VK_NULL_HANDLE;
    bool imgui_ready_ = false;
    bool panel_ = true, help_ = false;

    LoadedScene scene_;
    std::filesystem::file_time_type scene_mtime_{};
    double next_poll_ = 0.0;
    RenderSettings settings_;
    OrbitCamera camera_;
    std::unique_ptr<Renderer> full_, preview_;
    uint64_t epoch_ = 0, full_epoch_ = ~0ull, preview_epoch_ = ~0ull;  // settings/scene generation

    uint64_t view_version_ = 0;  // bumps on every camera, size or settings change
    double last_change_ = -1e9;
    // What is on screen, and the last full-quality frame (for screenshots).
    FrameImage shown_;
    FrameStats shown_stats_;
    Quality shown_quality_ = Quality::preview;
    uint64_t shown_version_ = ~0ull;
    FrameImage last_full_;
    FrameStats last_full_stats_;
    uint64_t last_full_version_ = ~0ull;
    std::vector<uint8_t> display_;  // shown_, scaled to the swapchain and encoded in its byte order
    SrgbTable srgb_;

    // Mouse drag.
    enum class Drag { none, orbit, pan } drag_ = Drag::none;
    double mouse_x_ = 0.0, mouse_y_ = 0.0;

    std::string status_;       // last message for the panel
    std::string scene_error_;  // reload error, until the next good load
    bool status_is_error_ = false;
    bool fatal_ = false;       // a render error in scripted mode
};

Result<void> Viewer::init(LoadedScene scene) {
    scene_ = std::move(scene);
    camera_.set_home(scene_.scene.camera);
    if (!opt_.scene_path.empty()) {
        std::error_code ec;
        scene_mtime_ = std::filesystem::last_write_time(opt_.scene_path, ec);
    }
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
    if (!opt_.quiet)
        std::fprintf(stderr, "device: %s, ray queries %s\n%s", ctx_.device_name.c_str(),
                     ctx_.has_ray_query ? "available" : "not available", opt_.frames ? "" : keys_help);
    return {};
}

Viewer::~Viewer() {
    vkDeviceWaitIdle(ctx_.device);
    if (imgui_ready_) {
        ImGui_ImplVulkan_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
    if (imgui_pool_) vkDestroyDescriptorPool(ctx_.device, imgui_pool_, nullptr);
    full_.reset();
    preview_.reset();
    swapchain_.reset();
}

// ---- input ----------------------------------------------------------------------------------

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

void Viewer::on_key(int key, int action, int mods) {
    (void)mods;
    if (action == GLFW_RELEASE) return;
    if (imgui_ready_ && ImGui::GetIO().WantCaptureKeyboard) return;
    const bool repeat = action == GLFW_REPEAT;
    auto cycle = [](uint32_t v, std::initializer_list<uint32_t> list) {
        auto it = std::find(list.begin(), list.end(), v);
        return (it == list.end() || it + 1 == list.end()) ? *list.begin() : *(it + 1);
    };
    switch (key) {
        case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(window_, GLFW_TRUE); break;
        case GLFW_KEY_R: camera_.reset(); touch(); break;
        case GLFW_KEY_F: {
            VkExtent2D e = swapchain_->extent();
            camera_.frame(scene_.gpu->bounds, float(e.width) / float(std::max(e.height, 1u)));
            touch();
            break;
        }
        case GLFW_KEY_B:
            if (repeat) break;
            if (!ctx_.has_ray_query) {
                set_status("surfaces: " + ctx_.device_name + " has no ray queries; staying on the BVH path");
                break;
            }
            settings_.surfaces = (full_ && full_->ray_query()) ? SurfacePath::bvh : SurfacePath::rayquery;
            settings_changed();
            break;
        case GLFW_KEY_H: if (!repeat) { settings_.hair = !settings_.hair; settings_changed(); } break;
        case GLFW_KEY_S: if (!repeat) { settings_.hair_shadows = !settings_.hair_shadows; settings_changed(); } break;
        case GLFW_KEY_L: if (!repeat) { settings_.lod = !settings_.lod; settings_changed(); } break;
        case GLFW_KEY_D:
            if (!repeat) {
                settings_.hair_shadow_mode = settings_.hair_shadow_mode == HairShadowMode::dom ? HairShadowMode::binary
                                                                                               : HairShadowMode::dom;
                settings_changed();
            }
            break;
        case GLFW_KEY_LEFT_BRACKET:
            if (settings_.shadow_res > 256) {
                settings_.shadow_res = std::max(256u, settings_.shadow_res / 2);
                settings_changed();
            }
            break;
        case GLFW_KEY_RIGHT_BRACKET:
            if (settings_.shadow_res < 4096) {
                settings_.shadow_res = std::min(4096u, settings_.shadow_res * 2);
                settings_changed();
            }
            break;
        case GLFW_KEY_P: if (!repeat) { settings_.pcf = cycle(settings_.pcf, {1, 3, 5, 7}); settings_changed(); } break;
        case GLFW_KEY_K:
            if (!repeat) {
                settings_.max_per_pixel = cycle(settings_.max_per_pixel, {8, 16, 32, 64});
                settings_changed();
            }
            break;
        case GLFW_KEY_F12:
        case GLFW_KEY_C: if (!repeat) take_screenshot(); break;
        case GLFW_KEY_TAB: if (!repeat) panel_ = !panel_; break;
        case GLFW_KEY_F1: if (!repeat) on_char('?'); break;
        default: break;
    }
}

void Viewer::on_char(unsigned int c) {
    if (imgui_ready_ && ImGui::GetIO().WantCaptureKeyboard) return;
    if (c != '?') return;
    help_ = !help_;
    panel_ = true;
    std::fputs(keys_help, stderr);
}

void Viewer::set_status(std::string s, bool error) {
    status_ = std::move(s);
    status_is_error_ = error;
    std::fprintf(stderr, "filiform-view: %s%s\n", error ? "error: " : "", status_.c_str());
    update_title();
}

// ---- frames ---------------------------------------------------------------------------------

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
        swapchain_dirty_ = false;
        requested_w_ = w;
        requested_h_ = h;
        if (imgui_ready_) ImGui_ImplVulkan_SetMinImageCount(swapchain_->min_image_count());
        touch();
        // Until the next frame is rendered, the last one stretched to the new size.
        if (!shown_.rgba.empty()) show(shown_);
    }
    return true;
}

Result<Renderer*> Viewer::renderer(Quality q) {
    VkExtent2D e = swapchain_->extent();
    uint32_t w = e.width, h = e.height;
    RenderSettings s = settings_;
    if (q == Quality::preview) {
        // A quarter of the pixels and no hair in the shadow maps: the two costs that grow with what
        // the final frame shows, not with the interaction.
        w = std::max(1u, (w + 1) / 2);
        h = std::max(1u, (h + 1) / 2);
        s.hair_shadows = false;
        s.fragment_budget = std::max<uint64_t>(s.fragment_budget / 4, 16ull << 20);
    }
    auto& r = q == Quality::full ? full_ : preview_;
    auto& r_epoch = q == Quality::full ? full_epoch_ : preview_epoch_;
    if (!r || r_epoch != epoch_ || r->scene().camera.width != w || r->scene().camera.height != h) {
        r.reset();  // free the old one's buffers first: two full-size pools may not fit
        Scene scene = scene_.scene;
        scene.camera = camera_.camera(w, h);
        FF_TRY(created, Renderer::create(ctx_, scene, scene_.gpu, s));
        r = std::move(created);
        r_epoch = epoch_;
    }
    r->set_camera(camera_.camera(w, h));
    return r.get();
}

Result<void> Viewer::render(Quality q) {
    uint64_t version = view_version_;
    FF_TRY(r, renderer(q));
    FrameStats stats;
    FF_TRY(image, r->render(&stats));
    shown_stats_ = stats;
    shown_quality_ = q;
    shown_version_ = version;
    if (q == Quality::full) {
        last_full_ = image;
        last_full_stats_ = stats;
        last_full_version_ = version;
        report_full(stats);
    }
    shown_ = std::move(image);
    show(shown_);
    return {};
}

void Viewer::show(const FrameImage& image) {
    VkExtent2D e = swapchain_->extent();
    display_.assign(size_t(e.width) * e.height * 4, 0);
    if (image.width == 0 || image.height == 0) return;
    // Nearest-neighbour scaling: previews are exactly half size, and a stretched stale frame is only
    // on screen until the next one is rendered.
    std::vector<uint32_t> sx(e.width);
    for (uint32_t x = 0; x < e.width; ++x) sx[x] = uint32_t(uint64_t(x) * image.width / e.width);
    const int r = swapchain_->bgra() ? 2 : 0, b = 2 - r;
    for (uint32_t y = 0; y < e.height; ++y) {
        const glm::vec4* src = image.rgba.data() + size_t(uint64_t(y) * image.height / e.height) * image.width;
        uint8_t* dst = display_.data() + size_t(y) * e.width * 4;
        for (uint32_t x = 0; x < e.width; ++x, dst += 4) {
            // Premultiplied colour is the picture over black, which is what a window without
            // transparency shows.
            const glm::vec4& p = src[sx[x]];
            dst[r] = srgb_(p.r);
            dst[1] = srgb_(p.g);
            dst[b] = srgb_(p.b);
            dst[3] = 255;
        }
    }
}

void Viewer::draw_panel() {
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    if (panel_) {
        ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowBgAlpha(0.75f);
        ImGui::Begin("filiform", &panel_, ImGuiWindowFlags_AlwaysAutoResize);
        ImGui::TextUnformatted(opt_.scene_path.empty() ? "built-in default scene" : opt_.scene_path.c_str());
        ImGui::Text("%s", ctx_.device_name.c_str());
        if (!scene_error_.empty()) {
            ImGui::PushTextWrapPos(420.0f);
            ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.35f, 1.0f), "scene not reloaded: %s", scene_error_.c_str());
            ImGui::PopTextWrapPos();
        }
        ImGui::Separator();
        const FrameStats& s = shown_stats_;
        ImGui::Text("shown: %s %ux%u, %s", shown_quality_ == Quality::full ? "full" : "preview", s.width, s.height,
                    s.surface_path.c_str());
        ImGui::Text("frame %.1f ms (GPU %.1f ms)", s.wall_ms, s.gpu_ms);
        if (ImGui::BeginTable("passes", 2, ImGuiTableFlags_SizingFixedFit)) {
            for (auto& [name, ms] : s.passes) {
                ImGui::TableNextRow();
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(name.c_str());
                ImGui::TableNextColumn();
                ImGui::Text("%8.2f ms", ms);
            }
            ImGui::EndTable();
        }
        ImGui::Text("%llu triangles, %llu strands, %llu segments", (unsigned long long)s.triangles,
                    (unsigned long long)s.strands, (unsigned long long)s.segments);
        if (settings_.lod)
            ImGui::Text("lod: %llu strands / %llu segments drawn, %llu culled, %llu thinned, %llu simplified",
                        (unsigned long long)s.lod_strands, (unsigned long long)s.lod_segments,
                        (unsigned long long)s.lod_culled, (unsigned long long)s.lod_thinned,
                        (unsigned long long)s.lod_simplified);
        ImGui::Text("%llu fragments, longest list %llu, %u band(s)", (unsigned long long)s.fragments,
                    (unsigned long long)s.max_list, s.bands);
        ImGui::Text("pixel overflow %llu, pool overflow %llu", (unsigned long long)s.pixel_overflow,
                    (unsigned long long)s.pool_overflow);
        if (last_full_version_ != ~0ull && shown_quality_ != Quality::full)
            ImGui::Text("last full frame %.0f ms", last_full_stats_.wall_ms);
        ImGui::Separator();

        // Controls: the same changes as the keys.
        bool rq = full_ ? full_->ray_query() : ctx_.has_ray_query;
        ImGui::BeginDisabled(!ctx_.has_ray_query);
        if (ImGui::RadioButton("BVH", !rq) && rq) {
            settings_.surfaces = SurfacePath::bvh;
            settings_changed();
        }
        ImGui::SameLine();
        if (ImGui::RadioButton("ray queries", rq) && !rq) {
            settings_.surfaces = SurfacePath::rayquery;
            settings_changed();
        }
        ImGui::EndDisabled();
        ImGui::SameLine();
        ImGui::TextDisabled("(B)");
        if (ImGui::Checkbox("hair (H)", &settings_.hair)) settings_changed();
        ImGui::SameLine();
        if (ImGui::Checkbox("hair shadows (S)", &settings_.hair_shadows)) settings_changed();
        bool dom = settings_.hair_shadow_mode == HairShadowMode::dom;
        if (ImGui::Checkbox("deep opacity (D)", &dom)) {
            settings_.hair_shadow_mode = dom ? HairShadowMode::dom : HairShadowMode::binary;
            settings_changed();
        }
        ImGui::SameLine();
        if (ImGui::Checkbox("level of detail (L)", &settings_.lod)) settings_changed();
        auto choose = [&](const char* label, uint32_t& value, std::initializer_list<uint32_t> list) {
            std::string current = std::to_string(value);
            ImGui::SetNextItemWidth(90.0f);
            if (ImGui::BeginCombo(label, current.c_str())) {
                for (uint32_t v : list) {
                    if (ImGui::Selectable(std::to_string(v).c_str(), v == value) && v != value) {
                        value = v;
                        settings_changed();
                    }
                }
                ImGui::EndCombo();
            }
        };
        choose("shadow res ([ ])", settings_.shadow_res, {256, 512, 1024, 2048, 4096});
        choose("PCF (P)", settings_.pcf, {1, 3, 5, 7});
        choose("per-pixel limit (K)", settings_.max_per_pixel, {8, 16, 32, 64});
        if (ImGui::Button("reset (R)")) { camera_.reset(); touch(); }
        ImGui::SameLine();
        if (ImGui::Button("frame (F)")) {
            VkExtent2D e = swapchain_->extent();
            camera_.frame(scene_.gpu->bounds, float(e.width) / float(std::max(e.height, 1u)));
            touch();
        }
        ImGui::SameLine();
        if (ImGui::Button("screenshot (F12)")) take_screenshot();
        if (!status_.empty()) {
            ImGui::PushTextWrapPos(420.0f);
            if (status_is_error_) ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.35f, 1.0f), "%s", status_.c_str());
            else ImGui::TextDisabled("%s", status_.c_str());
            ImGui::PopTextWrapPos();
        }
        if (help_) {
            ImGui::Separator();
            ImGui::TextUnformatted(keys_help);
        } else {
            ImGui::TextDisabled("? keys, Tab hides this panel");
        }
        ImGui::End();
    }
    ImGui::Render();
}

Result<void> Viewer::present() {
    draw_panel();
    ImDrawData* draw = ImGui::GetDrawData();
    auto status = swapchain_->present(display_.data(), [&](VkCommandBuffer cmd) {
        if (draw && draw->CmdListsCount > 0) ImGui_ImplVulkan_RenderDrawData(draw, cmd);
    });
    if (!status) return std::unexpected(status.error());
    if (*status == Swapchain::Status::out_of_date) swapchain_dirty_ = true;
    return {};
}

void Viewer::update_title() {
    std::string title = "filiform-view: " + (opt_.scene_path.empty() ? std::string("default scene") : opt_.scene_path);
    if (last_full_version_ != ~0ull) {
        char buf[160];
        const FrameStats& s = last_full_stats_;
        std::snprintf(buf, sizeof buf, "  %ux%u %.0f ms, %llu fragments", s.width, s.height, s.wall_ms,
                      (unsigned long long)s.fragments);
        title += buf;
    }
    if (!scene_error_.empty()) title += "  [scene error: " + scene_error_ + "]";
    glfwSetWindowTitle(window_, title.c_str());
}

void Viewer::report_full(const FrameStats& s) {
    update_title();
    if (opt_.quiet) return;
    std::string line = "frame " + std::to_string(s.width) + "x" + std::to_string(s.height) + " " + s.surface_path + ":";
    char buf[64];
    for (auto& [name, ms] : s.passes) {
        std::snprintf(buf, sizeof buf, " %s %.1f", name.c_str(), ms);
        line += buf;
    }
    std::snprintf(buf, sizeof buf, "; GPU %.1f ms, wall %.1f ms", s.gpu_ms, s.wall_ms);
    line += buf;
    line += "; " + std::to_string(s.fragments) + " fragments, " + std::to_string(s.bands) + " band(s)";
    if (s.pixel_overflow) line += ", " + std::to_string(s.pixel_overflow) + " px over the per-pixel limit";
    if (s.pool_overflow) line += ", " + std::to_string(s.pool_overflow) + " fragments dropped (pool overflow)";
    std::fprintf(stderr, "%s\n", line.c_str());
}

void Viewer::take_screenshot() {
    // The frame on screen may be a preview, or older than the view: render the full one it stands for.
    if (last_full_version_ != view_version_ || full_epoch_ != epoch_) {
        auto ok = render(Quality::full);
        if (!ok) {
            set_status(ok.error().message, true);
            return;
        }
    }
    std::string base = timestamp_name();
    for (const char* ext : {".png", ".exr"}) {
        auto ok = write_frame(base + ext, last_full_);
        if (!ok) {
            set_status(ok.error().message, true);
            return;
        }
    }
    set_status("wrote " + base + ".png and " + base + ".exr");
}

void Viewer::poll_scene_file() {
    if (opt_.scene_path.empty() || now_s() < next_poll_) return;
    next_poll_ = now_s() + 1.0;
    std::error_code ec;
    auto mtime = std::filesystem::last_write_time(opt_.scene_path, ec);
    if (ec || mtime == scene_mtime_) return;  // a file briefly missing while an editor saves is not a change
    scene_mtime_ = mtime;
    if (!opt_.quiet) std::fprintf(stderr, "filiform-view: %s changed, reloading\n", opt_.scene_path.c_str());
    auto loaded = load_scene(ctx_, opt_.scene_path, opt_.quiet);
    if (loaded) {
        // Renderer creation also validates (light count, image limits): try it before giving up the old scene.
        VkExtent2D e = swapchain_->extent();
        Scene probe = loaded->scene;
        probe.camera = camera_.camera(e.width, e.height);
        auto r = Renderer::create(ctx_, probe, loaded->gpu, settings_);
        if (!r) loaded = std::unexpected(r.error());
    }
    if (!loaded) {
        scene_error_ = loaded.error().message;
        set_status("scene not reloaded, keeping the last good one: " + scene_error_, true);
        return;
    }
    bool new_camera = !same_camera(loaded->scene.camera, scene_.scene.camera);
    full_.reset();
    preview_.reset();
    scene_ = std::move(*loaded);
    if (new_camera) camera_.set_home(scene_.scene.camera);
    scene_error_.clear();
    settings_changed();
    set_status("reloaded " + opt_.scene_path);
}

int Viewer::run_interactive() {
    while (!glfwWindowShouldClose(window_)) {
        glfwPollEvents();
        poll_scene_file();
        if (!sync_swapchain()) {
            glfwWaitEventsTimeout(0.1);  // minimized: nothing to draw into
            continue;
        }
        const bool moving = now_s() - last_change_ < quiet_seconds;
        bool rendered = false;
        Result<void> ok;
        if (moving && shown_version_ != view_version_) {
            ok = render(Quality::preview);
            rendered = true;
        } else if (!moving && (shown_version_ != view_version_ || shown_quality_ != Quality::full)) {
            ok = render(Quality::full);
            rendered = true;
        }
        if (!ok) {
            // Show the error and wait for the next change rather than retrying every frame.
            set_status(ok.error().message, true);
            shown_version_ = view_version_;
            shown_quality_ = Quality::full;
        }
        // Input that arrived during a long frame is handled before this frame is shown.
        if (rendered) glfwPollEvents();
        if (!sync_swapchain()) continue;
        auto presented = present();
        if (!presented) {
            std::fprintf(stderr, "filiform-view: error: %s\n", presented.error().message.c_str());
            return 1;
        }
        // Idle with nothing to render: wait for input, but wake up for the panel and the file poll.
        if (!rendered && !moving) glfwWaitEventsTimeout(1.0 / 30.0);
        else if (!rendered) glfwWaitEventsTimeout(0.01);
    }
    if (ctx_.validation_messages() > 0) {
        std::fprintf(stderr, "filiform-view: %u validation message(s)\n", ctx_.validation_messages());
        return 3;
    }
    return 0;
}

int Viewer::run_scripted() {
    auto error = [&](const std::string& m) {
        std::fprintf(stderr, "filiform-view: error: %s\n", m.c_str());
        return 1;
    };
    for (uint32_t i = 0; i < opt_.frames; ++i) {
        glfwPollEvents();
        const bool last = i + 1 == opt_.frames;
        uint64_t before = view_version_;
        if (opt_.resize_w && i == opt_.frames / 2) {
            glfwSetWindowSize(window_, int(opt_.resize_w), int(opt_.resize_h));
            // The X server answers asynchronously; give it a moment to report the new size.
            for (double until = now_s() + 3.0; now_s() < until;) {
                int w = 0, h = 0;
                glfwGetFramebufferSize(window_, &w, &h);
                if (uint32_t(w) == opt_.resize_w && uint32_t(h) == opt_.resize_h) break;
                glfwWaitEventsTimeout(0.02);
            }
        }
        if (opt_.orbit_deg != 0.0f) {
            camera_.orbit(opt_.orbit_deg / float(opt_.frames), 0.0f);
            touch();
        }
        // At least one try at a swapchain: a scripted window is never minimized, but recreation can
        // race a resize, so allow a few attempts.
        bool ready = false;
        for (int tries = 0; tries < 50 && !(ready = sync_swapchain()); ++tries) glfwWaitEventsTimeout(0.02);
        if (!ready) return error("the window has no area");
        // Frames that moved the view are previews, as in interactive use; the last one is full quality.
        Quality q = (!last && view_version_ != before) ? Quality::preview : Quality::full;
        auto ok = render(q);
        if (!ok) return error(ok.error().message);
        for (int tries = 0; tries < 3; ++tries) {
            if (!sync_swapchain()) continue;
            auto presented = present();
            if (!presented) return error(presented.error().message);
            if (!swapchain_dirty_) break;
        }
    }
    if (!opt_.screenshot.empty()) {
        auto ok = write_frame(opt_.screenshot, last_full_);
        if (!ok) return error(ok.error().message);
        if (!opt_.quiet)
            std::fprintf(stderr, "wrote %s (%ux%u)\n", opt_.screenshot.c_str(), last_full_.width, last_full_.height);
    }
    if (ctx_.validation_messages() > 0) {
        std::fprintf(stderr, "filiform-view: %u validation message(s)\n", ctx_.validation_messages());
        return 3;
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    auto parsed = parse_command_line(App::view, std::span<const char* const>(argv + 1, size_t(argc > 0 ? argc - 1 : 0)));
    if (!parsed) {
        std::fprintf(stderr, "filiform-view: error: %s\n", parsed.error().message.c_str());
        return 2;
    }
    if (parsed->help) {
        std::fputs(usage(App::view).c_str(), stdout);
        std::fputs("keys:\n", stdout);
        std::fputs(keys_help, stdout);
        return 0;
    }
    const CommandLine& opt = *parsed;
    auto error = [](const std::string& m) {
        std::fprintf(stderr, "filiform-view: error: %s\n", m.c_str());
        return 1;
    };

    // The scene file is checked before any window opens, so a bad file fails fast and quietly.
    if (!opt.scene_path.empty()) {
        auto parsed = load_scene_file(opt.scene_path);
        if (!parsed) return error(parsed.error().message);
    }

    glfwSetErrorCallback([](int, const char* msg) { std::fprintf(stderr, "filiform-view: glfw: %s\n", msg); });
    if (!glfwInit()) return error("cannot open a window (no display? DISPLAY or WAYLAND_DISPLAY must be set)");
    struct GlfwGuard {
        ~GlfwGuard() { glfwTerminate(); }
    } glfw_guard;
    if (!glfwVulkanSupported()) return error("glfw: no Vulkan loader or no window-system support for Vulkan");
    uint32_t n_ext = 0;
    const char** ext = glfwGetRequiredInstanceExtensions(&n_ext);
    if (!ext) return error("glfw: the window system offers no Vulkan surface extension");

    vk::ContextOptions copts;
    copts.validation = opt.validation;
    copts.instance_extensions.assign(ext, ext + n_ext);
    copts.swapchain = true;
    auto ctx = vk::Context::create(copts);
    if (!ctx) return error(ctx.error().message);

    if (!opt.quiet)
        std::fprintf(stderr, "scene: %s\n", opt.scene_path.empty() ? "built-in default" : opt.scene_path.c_str());
    auto scene = load_scene(**ctx, opt.scene_path, opt.quiet);
    if (!scene) return error(scene.error().message);

    // The window starts at the scene camera's resolution, so a scripted frame matches filiform-render.
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    GLFWwindow* window = glfwCreateWindow(int(scene->scene.camera.width), int(scene->scene.camera.height),
                                          "filiform-view", nullptr, nullptr);
    if (!window) return error("glfw: cannot create a window");
    VkSurfaceKHR surface = VK_NULL_HANDLE;
    VkResult r = glfwCreateWindowSurface((*ctx)->instance, window, nullptr, &surface);
    if (r != VK_SUCCESS) {
        glfwDestroyWindow(window);
        return error(std::string("vulkan: cannot create a window surface (") + vk::result_name(r) + ")");
    }

    int status = 0;
    {
        Viewer viewer(opt, **ctx, window, surface);
        auto ok = viewer.init(std::move(*scene));
        if (!ok) status = error(ok.error().message);
        else status = opt.frames ? viewer.run_scripted() : viewer.run_interactive();
    }
    // The surface belongs to the instance, the window to GLFW: both go before the context.
    vkDestroySurfaceKHR((*ctx)->instance, surface, nullptr);
    glfwDestroyWindow(window);
    uint32_t messages = (*ctx)->validation_messages();
    ctx->reset();
    if (status == 0 && messages > 0) status = 3;
    return status;
}
