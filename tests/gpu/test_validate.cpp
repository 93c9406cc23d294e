// validate() (engine/render/options.h): the device's limits, named by the flag that asked for too much.
#include <gtest/gtest.h>

#include "ff_shared.h"
#include "render/options.h"
#include "support.h"

using namespace ff;
using ff::test::context;

// The defaults work for any number of lights: a default deep-opacity resolution is halved until the lights' maps
// fit one storage buffer (fit_to_device), while one given on the command line is kept and, if too large, refused.
TEST(Validate, DefaultsFitTheDevice) {
    const uint64_t range = context().properties.limits.maxStorageBufferRange;
    for (uint32_t lights : {1u, 8u}) {
        SCOPED_TRACE(std::to_string(lights) + " light(s)");
        const RenderSettings fit = fit_to_device(RenderSettings{}, context(), lights);
        EXPECT_TRUE(validate(fit, context(), lights).has_value());
        const uint64_t full = uint64_t(1024) * 1024 * lights * 4 * FF_DOM_RECORD(fit.dom_layers);
        // The largest power of two up to 1024 whose maps fit.
        EXPECT_EQ(fit.dom_res, full <= range ? 1024u : (full / 4 <= range ? 512u : fit.dom_res));
        EXPECT_LE(uint64_t(fit.dom_res) * fit.dom_res * lights * 4 * FF_DOM_RECORD(fit.dom_layers), range);
        if (full > range) EXPECT_LT(fit.dom_res, 1024u);
        RenderSettings exact;
        std::string_view args[] = {"--dom-res", "1024"};
        for (const SettingOption& o : setting_options())
            if (o.name() == args[0]) ASSERT_FALSE(o.set(args[1].data(), exact).has_value());
        EXPECT_FALSE(exact.dom_res_auto);
        EXPECT_EQ(fit_to_device(exact, context(), lights).dom_res, 1024u);
        EXPECT_EQ(validate(exact, context(), lights).has_value(), full <= range);
    }
}

// Eight lights' shadow buffers at 4096^2 need 512 MiB: over lavapipe's 128 MiB storage-buffer limit, within
// NVIDIA's 4 GiB. The check follows the device's own limit.
TEST(Validate, ShadowBuffersWithinOneStorageBuffer) {
    const uint64_t range = context().properties.limits.maxStorageBufferRange;
    RenderSettings s;
    s.shadow_res = 4096;
    const uint64_t bytes = uint64_t(4096) * 4096 * 8 * 4;
    auto ok = validate(s, context(), 8);
    EXPECT_EQ(ok.has_value(), bytes <= range);
    if (!ok) {
        EXPECT_EQ(ok.error().message.rfind("--shadow-res: 8 light(s) at 4096^2", 0), 0u) << ok.error().message;
    }
    EXPECT_TRUE(validate(s, context(), 1).has_value() == (uint64_t(4096) * 4096 * 4 <= range));
}

TEST(Validate, DeepOpacityMapsWithinOneStorageBuffer) {
    const uint64_t range = context().properties.limits.maxStorageBufferRange;
    RenderSettings s;
    s.hair_shadow_mode = HairShadowMode::dom;
    s.dom_res = 8192;
    s.dom_layers = 16;
    const uint64_t bytes = uint64_t(8192) * 8192 * 2 * 4 * (16 + 1);
    ASSERT_GT(bytes, range) << "the case assumes a limit under 8.5 GiB";
    auto ok = validate(s, context(), 2);
    ASSERT_FALSE(ok.has_value());
    EXPECT_EQ(ok.error().message.rfind("--dom-layers: 16 deep-opacity layers for 2 light(s)", 0), 0u) << ok.error().message;
    // Binary shadows do not make the deep opacity maps: the same numbers are fine there.
    s.hair_shadow_mode = HairShadowMode::binary;
    EXPECT_TRUE(validate(s, context(), 2).has_value());
}

// Ranges come first, so a value out of range is reported as such even where the device would also refuse it.
TEST(Validate, RangesBeforeDeviceLimits) {
    RenderSettings s;
    s.pcf = 0;
    s.shadow_res = 16384;
    auto ok = validate(s, context(), 8);
    ASSERT_FALSE(ok.has_value());
    EXPECT_EQ(ok.error().message.rfind("--pcf: ", 0), 0u) << ok.error().message;
}
