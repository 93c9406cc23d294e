#include "support.h"

#include <cmath>
#include <cstdlib>
#include <memory>

namespace ff::test {

static std::unique_ptr<vk::Context> g_context;

vk::Context& context() {
    if (!g_context) {
        vk::ContextOptions o;
        o.validation = true;
        auto c = vk::Context::create(o);
        if (!c) {
            std::fprintf(stderr, "cannot create a Vulkan context: %s\n", c.error().message.c_str());
            std::abort();
        }
        g_context = std::move(*c);
    }
    return *g_context;
}

FrameImage render(const Scene& scene, const SceneGeometry& geo, const RenderSettings& settings, FrameStats* stats) {
    auto r = Renderer::create(context(), scene, geo, settings);
    if (!r) {
        ADD_FAILURE() << r.error().message;
        return {};
    }
    auto img = (*r)->render(stats);
    if (!img) {
        ADD_FAILURE() << img.error().message;
        return {};
    }
    return std::move(*img);
}

std::string dump_images(const std::string& name, const FrameImage& actual, const FrameImage* expected) {
    std::filesystem::path dir = std::filesystem::temp_directory_path() / "filiform-test-output";
    std::filesystem::create_directories(dir);
    (void)write_frame(dir / (name + ".actual.exr"), actual);
    if (expected) {
        (void)write_frame(dir / (name + ".expected.exr"), *expected);
        FrameImage diff = actual;
        for (size_t i = 0; i < diff.rgba.size() && i < expected->rgba.size(); ++i)
            diff.rgba[i] = glm::vec4(glm::abs(glm::vec3(actual.rgba[i] - expected->rgba[i])), 1.0f);
        (void)write_frame(dir / (name + ".diff.exr"), diff);
    }
    return dir.string();
}

CameraDesc square_camera(uint32_t w, uint32_t h, float world_width) {
    CameraDesc c;
    float dist = 1000.0f;
    float world_height = world_width * float(h) / float(w);
    c.eye = glm::vec3(0.0f, 0.0f, dist);
    c.target = glm::vec3(0.0f);
    c.up = glm::vec3(0, 1, 0);
    c.fov_y_deg = float(2.0 * std::atan(0.5 * world_height / dist) * 180.0 / M_PI);
    c.width = w;
    c.height = h;
    return c;
}

}  // namespace ff::test

int main(int argc, char** argv) {
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
