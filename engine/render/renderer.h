// One frame of filiform, as a short sequence of passes (README "How a frame is made"):
//   [shadow.mesh -> shadow.hair (-> shadow.opacity) -> shadow.composite]  first frame
//   surface -> lod -> strands.shade -> strands.bin -> strands.tile per band  every frame
//   (lists visibility: ... strands.shade -> [strands -> resolve] per band)
// The CLI, the viewer and the tests all render through this class.
#pragma once

#include <chrono>
#include <functional>
#include <memory>

#include "io/deep_image.h"
#include "io/image_io.h"
#include "render/resolve_pass.h"
#include "render/shadow_pass.h"
#include "render/strand_pass.h"
#include "render/tile_pass.h"
#include "render/lod_pass.h"
#include "render/raytrace_pass.h"
#include "render/surface_pass.h"

namespace ff {

// Whether the device can render a `width` x `height` image: each side within maxImageDimension2D, and the
// colour buffers within one storage buffer. The error names the sides as the caller spells them
// (`width_name`, `height_name`: "camera.width" from a scene, "--width" from the command line).
Result<void> check_image_size(const vk::Context& ctx, uint32_t width, uint32_t height, const std::string& width_name,
                              const std::string& height_name);

class Renderer {
public:
    // Settings are checked first (validate(), render/options.h): an error names the option.
    static Result<std::unique_ptr<Renderer>> create(vk::Context& ctx, const Scene& scene, const SceneGeometry& geometry,
                                                    const RenderSettings& settings);
    // Shares an uploaded scene between renderers (the viewer keeps a full and a preview resolution).
    // The scene must have been uploaded with ray-query structures if settings ask for them.
    static Result<std::unique_ptr<Renderer>> create(vk::Context& ctx, const Scene& scene,
                                                    std::shared_ptr<const GpuScene> gpu, const RenderSettings& settings);
    // Whether settings that passed validate() select ray queries on this device.
    static bool use_ray_query(const vk::Context& ctx, const RenderSettings& settings);
    // Renders one frame and reads it back. `progress` (done, total) reports long reference renders.
    // `proceed`, when given, is asked before each pass with the pass's name; when it answers false the frame
    // stops there and render() fails with Error::cancelled (the viewer cancels frames that input superseded).
    // A cancelled frame keeps nothing: shadow buffers it had begun are made again by the next frame.
    Result<FrameImage> render(FrameStats* stats = nullptr,
                              const std::function<void(uint32_t, uint32_t)>& progress = {},
                              const std::function<bool(const char*)>& proceed = {});

    // The frame as a deep image (io/deep_image.h): each pixel's strand fragments front to back (the nearest
    // max_per_pixel of them, then the farther ones merged into one sample as the blend does), the hairless
    // surface, the background. Needs the per-pixel lists: Visibility::lists and Method::blend. `flat` (if given)
    // gets the flat frame of the same fragments, which the deep image flattens to; `hair` and `hairless` the
    // layers a compositor asks for: the strands alone over nothing, and the hairless surface over the background.
    Result<DeepImage> render_deep(FrameStats* stats = nullptr, FrameImage* flat = nullptr, FrameImage* hair = nullptr,
                                  FrameImage* hairless = nullptr);

    // Moves the camera (same image size). Lights and shadow buffers are unaffected.
    void set_camera(const CameraDesc& camera);
    // Changes the lights (the same number, each of the same type). The shadow buffers are kept when only colours
    // and intensities changed, and made again on the next frame when a position, direction or cone did.
    void set_lights(const std::vector<LightDesc>& lights);
    const Scene& scene() const { return scene_; }
    const RenderSettings& settings() const { return settings_; }
    const GpuScene& gpu_scene() const { return *gpu_; }
    std::shared_ptr<const GpuScene> shared_gpu_scene() const { return gpu_; }
    bool ray_query() const { return surface_.ray_query; }
    // After render(): the strands (indices in GPU order) the level-of-detail pass kept in the
    // camera's view; every drawn strand without level of detail. For tests and tools.
    std::vector<uint32_t> drawn_strands() const;

private:
    Renderer() = default;
    uint32_t hair_method() const;  // FF_HAIR_* for the strand and resolve passes
    // The light views' thinning width, texels: --lod-px where level of detail and deep opacity maps are on, else 0
    // (the binary buffer marks a whole texel for any strand, so thinning would change it).
    float light_thin_px() const;

    // The frame as steps (renderer.cpp): each records one pass into a command buffer.
    struct Step {
        const char* name;  // the pass's name in FrameStats::passes; steps of one name add up
        std::function<void(VkCommandBuffer)> record;
    };
    struct PassTimes {
        std::vector<std::pair<std::string, double>> passes;  // milliseconds, in first-run order
        void add(const std::string& name, double ms);
    };
    struct VisibilityReport {
        uint32_t bands = 1, retries = 0;
    };
    std::vector<Step> frame_steps();                                        // shadows .. shading (+ tile counts)
    std::vector<Step> visibility_steps(const std::vector<TileBand>& bands);  // tiles per band, or the lists' bands
    // The one timing policy. False when proceed_ stopped the frame before one of the steps.
    [[nodiscard]] bool run_steps(const std::vector<Step>& steps, PassTimes& times);
    FrameImage read_back(const vk::Buffer& color, const vk::Buffer& depth) const;
    FrameStats collect_stats(const PassTimes& times, const VisibilityReport& vis,
                             std::chrono::steady_clock::time_point t0) const;
    const DrawList* hair_list() const;  // the camera's draw list, or none without hair

    vk::Context* ctx_ = nullptr;
    Scene scene_;
    RenderSettings settings_;
    std::shared_ptr<const GpuScene> gpu_;
    ShadowPass shadow_;
    SurfacePass surface_;
    StrandPass strands_;
    ResolvePass resolve_;             // lists visibility only
    std::optional<TilePass> tiles_;   // tiled visibility (mask, independent)
    std::optional<RaytracePass> raytrace_;  // created on first use of Method::raytrace
    std::optional<LodPass> lod_;            // with settings.lod
    const DrawList* camera_list() const;    // the camera's draw list: the LOD pass's, or the full one
    const std::function<bool(const char*)>* proceed_ = nullptr;  // during render(): its `proceed`
    vk::Timer timer_;
    vk::Buffer frame_, surface_color_, surface_depth_, out_color_, out_depth_;
    bool mesh_shadows_valid_ = false;
    bool hair_shadows_valid_ = false;  // shadow buffers are camera-independent: made once, on the first frame
    uint32_t bands_ = 1;  // kept between frames: the next frame starts with what the last one needed
};

}  // namespace ff
