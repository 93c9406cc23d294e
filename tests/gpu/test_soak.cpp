// Soak: hundreds of frames, and scenes loaded, rendered and dropped again and again (what the viewer's hot
// reload does), with good and bad scenes mixed, through one Vulkan context. Memory must stay flat: the
// context's device memory (every buffer and image, counted by vk::Buffer/vk::Image) returns exactly to its
// baseline, and the process's resident memory grows by less than a stated bound after a warm-up (the driver
// compiles and caches shaders during the first frames; a leak of one frame's smallest buffer, 96x72 floats,
// would add 27 KiB a frame: 8 MiB over 300 frames).
#include <unistd.h>

#include <cstdio>
#include <string>

#include "support.h"

namespace ff::test {
namespace {

// Resident memory of this process, bytes (/proc/self/statm, second field, in pages).
uint64_t resident_bytes() {
    FILE* f = std::fopen("/proc/self/statm", "r");
    if (!f) return 0;
    unsigned long long size = 0, resident = 0;
    const int n = std::fscanf(f, "%llu %llu", &size, &resident);
    std::fclose(f);
    return n == 2 ? resident * uint64_t(sysconf(_SC_PAGESIZE)) : 0;
}

constexpr uint64_t kMiB = uint64_t{1} << 20;

// Two small scenes that differ in everything the renderer sizes by: resolution, lights, meshes, strand and
// point counts.
const char* scene_a = R"({
  "camera": {"eye": [0, 1.5, 1.6], "target": [0, 1.4, 0], "fov_y": 35, "width": 96, "height": 72},
  "lights": [ {"type": "directional", "direction": [-0.6, -0.5, -0.7]},
              {"type": "spot", "position": [0.8, 2.6, 1.0], "direction": [-0.8, -1.2, -1.0], "cone_deg": 30} ],
  "meshes": [ {"shape": "sphere", "radius": 0.3, "subdivisions": 24, "translate": [0, 1.4, 0]},
              {"shape": "plane", "size": [3, 3], "translate": [0, 1.0, 0]} ],
  "hair": [ {"generator": "scalp", "seed": 3, "count": 400, "segments": 8, "length": 0.4,
             "sphere": {"center": [0, 1.4, 0], "radius": 0.3}} ] })";
const char* scene_b = R"({
  "camera": {"eye": [0, 0.6, 2.5], "target": [0, 0.1, 0], "fov_y": 40, "width": 80, "height": 60},
  "lights": [ {"type": "spot", "position": [1, 2, 1], "direction": [-1, -2, -1], "cone_deg": 40} ],
  "meshes": [ {"shape": "plane", "size": [2, 2]} ],
  "hair": [ {"generator": "grass", "seed": 5, "count": 900, "segments": 5, "size": [1.5, 1.5]} ] })";

Scene parse(const char* text) {
    auto parsed = parse_scene_json(text, "soak.json");
    EXPECT_TRUE(parsed.has_value()) << (parsed ? "" : parsed.error().message);
    return parsed ? parsed->scene : Scene{};
}

class Soak : public GpuTest {};

// 300 frames with the shadow buffers remade every frame (as moving hair needs), on the tiled and the list
// visibility: no allocation after the first frame, and resident memory flat.
TEST_F(Soak, FramesHoldMemoryFlat) {
    Scene scene = parse(scene_a);
    auto geo = load_geometry(scene);
    ASSERT_TRUE(geo.has_value()) << geo.error().message;
    for (Visibility v : {Visibility::lists, Visibility::mask}) {
        RenderSettings settings;
        settings.cache_shadows = false;
        settings.shadow_res = 256;
        settings.visibility = v;
        auto r = Renderer::create(context(), scene, *geo, settings);
        ASSERT_TRUE(r.has_value()) << r.error().message;
        uint64_t device = 0, rss = 0;
        uint32_t allocations = 0;
        for (int frame = 0; frame < 150; ++frame) {
            auto img = (*r)->render();
            ASSERT_TRUE(img.has_value()) << img.error().message;
            if (frame == 9) {
                device = context().device_memory_bytes();
                allocations = context().device_allocations();
                rss = resident_bytes();
            }
        }
        EXPECT_EQ(context().device_memory_bytes(), device) << "device memory changed between frames 10 and 150";
        EXPECT_EQ(context().device_allocations(), allocations);
        const uint64_t grown = resident_bytes() - std::min(rss, resident_bytes());
        EXPECT_LT(grown, 8 * kMiB) << "resident memory grew by " << grown / kMiB << " MiB over 140 frames";
        std::printf("[ soak     ] %s: 150 frames, resident memory %+.1f MiB after frame 10, device %.1f MiB in %u "
                    "allocations\n",
                    v == Visibility::lists ? "lists" : "mask", double(resident_bytes()) / kMiB - double(rss) / kMiB,
                    double(device) / kMiB, allocations);
    }
}

// Buffers of 2 MiB or more on a CPU device live in host memory of our own, in huge pages, rounded up to whole
// huge pages (vk::Buffer::create): they hold what the host and the device write, and dropping them returns the
// context's count exactly (the count once took the requirement's size on allocation and the rounded size on
// release).
TEST_F(Soak, LargeBuffersKeepTheirDataAndReturnMemory) {
    vk::Context& ctx = context();
    const uint64_t device_before = ctx.device_memory_bytes();
    const uint32_t allocations_before = ctx.device_allocations();
    for (VkDeviceSize size : {VkDeviceSize(2 << 20) + 4096, VkDeviceSize(3 << 20) + 20, VkDeviceSize(64) << 20}) {
        auto b = vk::Buffer::create(ctx, size, 0, vk::Memory::gpu, "soak test");
        ASSERT_TRUE(b.has_value()) << b.error().message;
        if (ctx.host_import_alignment) {
            EXPECT_TRUE(b->imported()) << size << " bytes";
        }
        EXPECT_GE(ctx.device_memory_bytes() - device_before, size);
        // The host writes the first half, the device fills the second; both read back.
        const VkDeviceSize half = size / 8 * 4;
        std::vector<uint32_t> pattern(half / 4);
        for (size_t i = 0; i < pattern.size(); ++i) pattern[i] = uint32_t(i * 2654435761u);
        ASSERT_TRUE(vk::upload(ctx, *b, pattern.data(), half).has_value());
        ctx.run([&](VkCommandBuffer cmd) { vkCmdFillBuffer(cmd, b->handle, half, (size - half) / 4 * 4, 0x5eed1234u); });
        std::vector<uint32_t> back(size / 4);
        vk::download(ctx, *b, back.data(), back.size() * 4);
        for (size_t i = 0; i < back.size(); ++i) {
            const uint32_t want = i < pattern.size() ? pattern[i] : 0x5eed1234u;
            ASSERT_EQ(back[i], want) << "word " << i << " of " << size << " bytes";
        }
    }
    EXPECT_EQ(ctx.device_memory_bytes(), device_before);
    EXPECT_EQ(ctx.device_allocations(), allocations_before);
}

// Reload, as the viewer does it: parse, load, upload, create, render, drop; bad scenes in between (a JSON
// error, a bad field, and a good scene with settings the renderer refuses only after the upload, so a
// half-built renderer is dropped). After every cycle the device memory is back at its baseline exactly.
TEST_F(Soak, ReloadLoopReturnsMemory) {
    const uint64_t device_before = context().device_memory_bytes();
    const uint32_t allocations_before = context().device_allocations();
    uint64_t rss = 0;
    constexpr int cycles = 24;
    for (int cycle = 0; cycle < cycles; ++cycle) {
        {
            Scene scene = parse(cycle % 2 ? scene_b : scene_a);
            auto geo = load_geometry(scene);
            ASSERT_TRUE(geo.has_value()) << geo.error().message;
            RenderSettings settings;
            settings.shadow_res = 256;
            settings.visibility = cycle % 3 == 0 ? Visibility::mask : Visibility::lists;
            auto r = Renderer::create(context(), scene, *geo, settings);
            ASSERT_TRUE(r.has_value()) << r.error().message;
            for (int frame = 0; frame < 2; ++frame) ASSERT_TRUE((*r)->render().has_value());

            settings.pcf = 40;  // refused by Renderer::create after the scene is on the device
            auto refused = Renderer::create(context(), scene, *geo, settings);
            ASSERT_FALSE(refused.has_value());
        }
        EXPECT_FALSE(parse_scene_json("{\"camera\": {\"fov_y\": 40,", "soak.json").has_value());
        EXPECT_FALSE(parse_scene_json(R"({"lights": [{"type": "laser"}]})", "soak.json").has_value());
        ASSERT_EQ(context().device_memory_bytes(), device_before) << "cycle " << cycle;
        ASSERT_EQ(context().device_allocations(), allocations_before) << "cycle " << cycle;
        if (cycle == 3) rss = resident_bytes();
    }
    const uint64_t grown = resident_bytes() - std::min(rss, resident_bytes());
    EXPECT_LT(grown, 16 * kMiB) << "resident memory grew by " << grown / kMiB << " MiB over " << cycles - 4
                                << " reloads";
    std::printf("[ soak     ] %d reloads: resident memory %+.1f MiB after reload 4; device memory back to %.1f MiB\n",
                cycles, double(resident_bytes()) / kMiB - double(rss) / kMiB, double(device_before) / kMiB);
}


// A frame cancelled at a pass boundary (Renderer::render's `proceed`, as the viewer cancels frames that input
// superseded) fails with Error::cancelled and keeps nothing: cancelled inside the first frame's shadow passes,
// inside a later frame's visibility, or before anything, the next frame equals a fresh renderer's to the bit.
// `proceed` sees the frame's passes in order, the same names FrameStats reports.
class CancelledFrame : public GpuTest {};

TEST_F(CancelledFrame, KeepsNothing) {
    Scene scene = parse(scene_a);
    auto geo = load_geometry(scene);
    ASSERT_TRUE(geo.has_value()) << geo.error().message;
    for (Visibility v : {Visibility::lists, Visibility::mask}) {
        SCOPED_TRACE(v == Visibility::mask ? "mask" : "lists");
        RenderSettings settings;
        settings.shadow_res = 256;
        settings.visibility = v;
        auto fresh = Renderer::create(context(), scene, *geo, settings);
        ASSERT_TRUE(fresh.has_value()) << fresh.error().message;
        // A first frame's passes in the order they run (a name may come back: the tiles' binning has a count walk
        // before shading and a write walk after it), each run of one name once.
        std::vector<std::string> first_passes;
        auto expected = (*fresh)->render(nullptr, {}, [&](const char* pass) {
            if (first_passes.empty() || first_passes.back() != pass) first_passes.push_back(pass);
            return true;
        });
        ASSERT_TRUE(expected.has_value()) << expected.error().message;
        ASSERT_GE(first_passes.size(), 5u);

        // Every pass of a first frame in turn as the one that is cancelled.
        for (size_t stop_at = 0; stop_at < first_passes.size(); ++stop_at) {
            SCOPED_TRACE("cancelled before " + first_passes[stop_at]);
            auto r = Renderer::create(context(), scene, *geo, settings);
            ASSERT_TRUE(r.has_value()) << r.error().message;
            std::vector<std::string> seen;
            auto cancelled = (*r)->render(nullptr, {}, [&](const char* pass) {
                // Steps of one name add up in FrameStats: count distinct names in first-run order.
                if (seen.empty() || seen.back() != pass) seen.push_back(pass);
                return !(seen.size() == stop_at + 1);
            });
            ASSERT_FALSE(cancelled.has_value());
            EXPECT_TRUE(cancelled.error().cancelled) << cancelled.error().message;
            ASSERT_EQ(seen.size(), stop_at + 1);
            for (size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], first_passes[i]);
            auto next = (*r)->render();
            ASSERT_TRUE(next.has_value()) << next.error().message;
            EXPECT_TRUE(next->rgba == expected->rgba) << "the frame after the cancelled one differs";
            EXPECT_TRUE(next->depth == expected->depth);
            // And a cancel in the middle of a later frame (the shadow buffers cached by then).
            auto late = (*r)->render(nullptr, {}, [](const char* pass) { return std::string(pass) != "strands.shade"; });
            ASSERT_FALSE(late.has_value());
            EXPECT_TRUE(late.error().cancelled);
            auto again = (*r)->render();
            ASSERT_TRUE(again.has_value()) << again.error().message;
            EXPECT_TRUE(again->rgba == expected->rgba);
        }
    }
}

// Renderer::set_lights, as a sequence changes its lights: a dimmer light keeps the shadow buffers, a moved one
// has them made again; either way the frame equals a fresh renderer's with those lights, to the bit.
class SetLights : public GpuTest {};

TEST_F(SetLights, EqualsAFreshRenderer) {
    Scene scene = parse(scene_a);
    auto geo = load_geometry(scene);
    ASSERT_TRUE(geo.has_value()) << geo.error().message;
    RenderSettings settings;
    settings.shadow_res = 256;
    auto r = Renderer::create(context(), scene, *geo, settings);
    ASSERT_TRUE(r.has_value()) << r.error().message;
    ASSERT_TRUE((*r)->render().has_value());
    Scene dim = scene, moved = scene;
    dim.lights[0].intensity *= 0.5f;
    moved.lights[0].position += glm::vec3(0.4f, 0.0f, -0.3f);
    for (const Scene* next : {&dim, &moved}) {
        SCOPED_TRACE(next == &dim ? "dimmer" : "moved");
        (*r)->set_lights(next->lights);
        FrameStats stats;
        auto got = (*r)->render(&stats);
        ASSERT_TRUE(got.has_value()) << got.error().message;
        bool remade = false;
        for (auto& [name, ms] : stats.passes) remade |= name == "shadow.mesh";
        EXPECT_EQ(remade, next == &moved) << "shadow buffers " << (remade ? "remade" : "kept");
        // The lit fractions S_i follow the shadow buffers: kept for the dimmer light (its radiance is applied
        // after them), every shaded point's looked up again for the moved one.
        EXPECT_GT(stats.points_shaded, 0u);
        EXPECT_LE(stats.points_shaded, stats.lod_segments + stats.lod_strands) << "at most every drawn point";
        if (next == &dim) EXPECT_EQ(stats.points_relit, 0u);
        else EXPECT_EQ(stats.points_relit, stats.points_shaded);
        const FrameImage want = render(*next, *geo, settings);  // a fresh renderer's frame (support.h)
        ASSERT_FALSE(want.rgba.empty());
        EXPECT_TRUE(got->rgba == want.rgba);
    }
}

// Renderer::set_camera keeps the shadow buffers and the strand points' lit fractions S_i (hair_shade.comp). A point's
// S_i depends on its tangent, which the level of detail changes with the distance, so they are kept only where the
// tangent is the same: a frame after a move equals a fresh renderer's frame at the new camera, to the bit, and it
// looked up only the points whose tangent changed; a second frame at that camera looks up none.
class SetCamera : public GpuTest {};

TEST_F(SetCamera, KeepsTheLitFractionsAndEqualsAFreshRenderer) {
    Scene scene = parse(scene_a);
    auto geo = load_geometry(scene);
    ASSERT_TRUE(geo.has_value()) << geo.error().message;
    RenderSettings settings;
    settings.shadow_res = 256;
    Scene far = scene;
    far.camera.eye = far.camera.target + 5.0f * (scene.camera.eye - scene.camera.target);  // coarser strands
    auto r = Renderer::create(context(), far, *geo, settings);
    ASSERT_TRUE(r.has_value()) << r.error().message;
    FrameStats first;
    ASSERT_TRUE((*r)->render(&first).has_value());
    EXPECT_EQ(first.points_relit, first.points_shaded) << "a first frame looks up every point it shades";
    EXPECT_GT(first.points_shaded, 0u);
    EXPECT_GT(first.lod_simplified, 0u) << "the far view should simplify the strands";
    (*r)->set_camera(scene.camera);
    FrameStats moved, again;
    auto got = (*r)->render(&moved);
    ASSERT_TRUE(got.has_value()) << got.error().message;
    const uint64_t drawn = moved.lod_segments + moved.lod_strands;
    EXPECT_GT(moved.points_relit, 0u) << "nearer, the level of detail keeps more points: their tangents changed";
    EXPECT_LE(moved.points_shaded, drawn);
    EXPECT_LT(moved.points_relit, moved.points_shaded) << "points whose tangent did not change keep their S_i";
    const FrameImage want = render(scene, *geo, settings);  // a fresh renderer's frame (support.h)
    ASSERT_FALSE(want.rgba.empty());
    EXPECT_TRUE(got->rgba == want.rgba) << "the frame with kept lit fractions differs from a fresh one";
    auto same = (*r)->render(&again);
    ASSERT_TRUE(same.has_value()) << same.error().message;
    EXPECT_EQ(again.points_relit, 0u);
    EXPECT_TRUE(same->rgba == want.rgba);
}

}  // namespace
}  // namespace ff::test
