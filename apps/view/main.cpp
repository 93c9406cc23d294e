// filiform-view: the interactive viewer (viewer.h). This file opens the window and the window's Vulkan device;
// the scene is loaded and rendered by the render thread (render_worker.h) on a device of its own.
#include <cstdio>
#include <span>
#include <string>

#include "command_line.h"
#include "viewer.h"

using namespace ff;

int main(int argc, char** argv) {
    auto parsed = parse_command_line(App::view, std::span<const char* const>(argv + 1, size_t(argc > 0 ? argc - 1 : 0)));
    if (!parsed) {
        std::fprintf(stderr, "filiform-view: error: %s\n", parsed.error().message.c_str());
        return 2;
    }
    const CommandLine& opt = *parsed;
    if (opt.help) {
        std::fputs(usage(App::view).c_str(), stdout);
        std::fputs("keys:\n", stdout);
        std::fputs(view::Viewer::help_text().c_str(), stdout);
        return 0;
    }
    auto error = [](const std::string& m) {
        std::fprintf(stderr, "filiform-view: error: %s\n", m.c_str());
        return 1;
    };

    // The scene file is read before any window opens, so that a bad file fails fast and quietly; the window
    // starts at the scene camera's resolution, so that a scripted frame matches filiform-render's.
    CameraDesc camera = default_scene().camera;
    if (!opt.scene_path.empty()) {
        auto scene = load_scene_file(opt.scene_path);
        if (!scene) return error(scene.error().message);
        camera = scene->scene.camera;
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
    copts.ray_query = false;  // the window's device only shows frames
    copts.instance_extensions.assign(ext, ext + n_ext);
    copts.swapchain = true;
    auto ctx = vk::Context::create(copts);
    if (!ctx) return error(ctx.error().message);
    if (!opt.quiet)
        std::fprintf(stderr, "scene: %s\n", opt.scene_path.empty() ? "built-in default" : opt.scene_path.c_str());

    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    GLFWwindow* window = glfwCreateWindow(int(camera.width), int(camera.height), "filiform-view", nullptr, nullptr);
    if (!window) return error("glfw: cannot create a window");
    VkSurfaceKHR surface = VK_NULL_HANDLE;
    VkResult r = glfwCreateWindowSurface((*ctx)->instance, window, nullptr, &surface);
    if (r != VK_SUCCESS) {
        glfwDestroyWindow(window);
        return error(std::string("vulkan: cannot create a window surface (") + vk::result_name(r) + ")");
    }

    int status = 0;
    {
        view::Viewer viewer(opt, **ctx, window, surface);
        auto ok = viewer.init();
        status = ok ? viewer.run() : error(ok.error().message);
    }
    // The surface belongs to the instance, the window to GLFW: both go before the context.
    vkDestroySurfaceKHR((*ctx)->instance, surface, nullptr);
    glfwDestroyWindow(window);
    uint32_t messages = (*ctx)->validation_messages();
    ctx->reset();
    if (status == 0 && messages > 0) status = 3;
    return status;
}
