// Shared set-up for GPU tests: one Vulkan context for the whole test binary, created with the
// Khronos validation layer; every test fails if the layer reported anything during it.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "io/image_io.h"
#include "render/renderer.h"
#include "scene/scene_geometry.h"
#include "vk/context.h"

namespace ff::test {

vk::Context& context();

// Fails the current test on validation messages emitted since the fixture started.
class GpuTest : public ::testing::Test {
protected:
    void SetUp() override { start_ = context().validation_messages(); }
    void TearDown() override {
        EXPECT_EQ(context().validation_messages(), start_)
            << "validation layer: " << context().last_validation_message();
    }

private:
    uint32_t start_ = 0;
};

// Renders a scene with its geometry through the real renderer; asserts success.
FrameImage render(const Scene& scene, const SceneGeometry& geo, const RenderSettings& settings = {},
                  FrameStats* stats = nullptr);

// Writes actual (and, if given, expected and |difference|) images to the test output folder for a
// failed image comparison; returns the folder.
std::string dump_images(const std::string& name, const FrameImage& actual, const FrameImage* expected = nullptr);

// A camera looking down -Z at the plane z = 0 so that the square [-s/2, s/2]^2 fills a w x h image:
// pixel (x, y) covers world [x0 + x*s/w, ...]. Orthographic-like: very far away with a narrow fov.
CameraDesc square_camera(uint32_t w, uint32_t h, float world_width);

}  // namespace ff::test
