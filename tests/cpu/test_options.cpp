// The render settings' option table (engine/render/options.h): what the parser accepts, the range check accepts;
// what the range check refuses names the flag; and the table is what --help prints.
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "render/options.h"

using namespace ff;

namespace {

// Values that probe every kind of option: integers at and around the ranges' ends, fractions, words.
const std::vector<std::string> probes = {"0", "1", "2", "3", "4", "5", "9", "15", "16", "17", "32", "64", "65", "128",
                                         "129", "1024", "1025", "16384", "16385", "4294967295", "4294967296", "-1",
                                         "0.5", "1.5", "0.25", "1e-30", "1e30", "inf", "nan", "", "abc", "on", "off",
                                         "auto", "bvh", "rayquery", "blend", "unsorted", "zbuffer", "wboit",
                                         "raytrace", "mask", "independent", "lists", "binary", "dom", "none", "edges", "all"};

}  // namespace

TEST(Options, DefaultSettingsAreInRange) { EXPECT_TRUE(check_setting_ranges(RenderSettings{}).has_value()); }

TEST(Options, FlagsAreUniqueAndDocumented) {
    std::set<std::string> seen;
    for (const SettingOption& o : setting_options()) {
        EXPECT_TRUE(seen.insert(std::string(o.name())).second) << o.name();
        EXPECT_TRUE(o.name().starts_with("--")) << o.name();
        EXPECT_FALSE(o.help.empty()) << o.name();
        EXPECT_TRUE(o.set) << o.name();
    }
    for (const char* f : {"--surfaces", "--method", "--visibility", "--hair-shadows", "--lod", "--no-hair", "--pcf"})
        EXPECT_TRUE(seen.count(f)) << f << " is missing from the table";
}

// Whatever a flag accepts, validate()'s range check accepts; a refused value leaves the settings untouched.
TEST(Options, AcceptedValuesPassTheRangeCheck) {
    for (const SettingOption& o : setting_options()) {
        int accepted = 0;
        for (const std::string& v : probes) {
            RenderSettings s;
            const RenderSettings before = s;
            auto wrong = o.set(o.metavar.empty() ? nullptr : v.c_str(), s);
            if (wrong) {
                EXPECT_FALSE(wrong->empty()) << o.name() << " " << v;
                // Untouched: the range check still passes and the defaults' fields are the same.
                EXPECT_TRUE(check_setting_ranges(s).has_value()) << o.name() << " " << v;
                EXPECT_EQ(s.pcf, before.pcf);
                EXPECT_EQ(s.shadow_res, before.shadow_res);
                EXPECT_EQ(s.lod_px, before.lod_px);
                continue;
            }
            ++accepted;
            auto ok = check_setting_ranges(s);
            EXPECT_TRUE(ok.has_value()) << o.name() << " " << v << " was parsed, then refused: " << ok.error().message;
        }
        EXPECT_GT(accepted, 0) << o.name() << " accepts none of the probe values";
    }
}

// A setting made out of range by code (the viewer's keys, a test) is refused, naming the flag a user would type.
TEST(Options, OutOfRangeNamesTheFlag) {
    struct Case {
        const char* flag;
        void (*spoil)(RenderSettings&);
    };
    const Case cases[] = {
        {"--pcf", [](RenderSettings& s) { s.pcf = 40; }},
        {"--spp", [](RenderSettings& s) { s.raytrace_spp = 5; }},  // not a square
        {"--dom-layers", [](RenderSettings& s) { s.dom_layers = 0; }},
        {"--max-per-pixel", [](RenderSettings& s) { s.max_per_pixel = 129; }},
        {"--lod-px", [](RenderSettings& s) { s.lod_px = 0.0f; }},
        {"--dom-growth", [](RenderSettings& s) { s.dom_growth = 0.5f; }},  // 0 means "span the hair", else >= 1
        {"--fragment-budget", [](RenderSettings& s) { s.fragment_budget = 1000; }},
        {"--shadow-res", [](RenderSettings& s) { s.shadow_res = 8; }},
    };
    for (const Case& c : cases) {
        RenderSettings s;
        c.spoil(s);
        auto ok = check_setting_ranges(s);
        ASSERT_FALSE(ok.has_value()) << c.flag;
        EXPECT_EQ(ok.error().message.rfind(std::string(c.flag) + ": ", 0), 0u) << ok.error().message;
    }
}

// The range a flag accepts is the range the check holds: both ends in, one past each out.
TEST(Options, ParserAndCheckShareTheRange) {
    struct Case {
        const char* flag;
        uint32_t RenderSettings::*field;
        uint32_t lo, hi;
    };
    const Case cases[] = {{"--pcf", &RenderSettings::pcf, 1, 15},
                          {"--dom-pcf", &RenderSettings::dom_pcf, 1, 15},
                          {"--surface-spp", &RenderSettings::surface_spp, 1, 32},
                          {"--max-per-pixel", &RenderSettings::max_per_pixel, 1, 128},
                          {"--shadow-res", &RenderSettings::shadow_res, 16, 16384},
                          {"--dom-res", &RenderSettings::dom_res, 16, 16384}};
    for (const Case& c : cases) {
        const SettingOption* o = nullptr;
        for (const SettingOption& x : setting_options())
            if (x.name() == c.flag) o = &x;
        ASSERT_NE(o, nullptr) << c.flag;
        for (uint32_t v : {c.lo - 1, c.lo, c.hi, c.hi + 1}) {
            const bool in = v >= c.lo && v <= c.hi;
            RenderSettings parsed;
            EXPECT_EQ(!o->set(std::to_string(v).c_str(), parsed).has_value(), in) << c.flag << " " << v;
            RenderSettings direct;
            direct.*c.field = v;
            EXPECT_EQ(check_setting_ranges(direct).has_value(), in) << c.flag << " " << v;
        }
    }
}

TEST(Options, UsageBlockAlignsAndWraps) {
    EXPECT_EQ(option_usage("--pcf", "K", "kernel"), "  --pcf K                  kernel\n");
    EXPECT_EQ(option_usage("--x", "", "one\ntwo"), "  --x                      one\n                           two\n");
    // A flag too long for the column puts its help on the next line.
    EXPECT_EQ(option_usage("--a-very-long-option-name", "VALUE", "h"),
              "  --a-very-long-option-name VALUE\n                           h\n");
}
