// The viewer's control table (apps/view/controls.h): one row per control drives its key and its panel widget.
// Keys toggle, step a choice (cycling with one key, clamped with a pair), act, ignore key repeat where a held key
// would flicker a toggle, and name why a disabled control does nothing.
#include <string>
#include <vector>

#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include "view/controls.h"

namespace ff::view {
namespace {

struct Fixture {
    bool hair = true, rq = false;
    uint32_t res = 1024, pcf = 3;
    int resets = 0;
    std::vector<Control> table;
    std::string said;

    Fixture() {
        Control h;
        h.kind = Control::Kind::toggle;
        h.label = std::string("hair");
        h.key_names = std::string("H");
        h.keys = {GLFW_KEY_H};
        h.get = [this] { return hair; };
        h.set = [this](bool v) { hair = v; };
        table.push_back(h);
        Control b = h;
        b.label = std::string("ray queries");
        b.key_names = std::string("B");
        b.keys = {GLFW_KEY_B};
        b.get = [this] { return rq; };
        b.set = [this](bool v) { rq = v; };
        b.enabled = [] { return false; };
        b.why_disabled = [] { return std::string("no ray queries on this device"); };
        table.push_back(b);
        Control r;
        r.kind = Control::Kind::choice;
        r.label = std::string("shadow res");
        r.key_names = std::string("[ ]");
        r.keys = {GLFW_KEY_RIGHT_BRACKET};
        r.keys_back = {GLFW_KEY_LEFT_BRACKET};
        r.repeats = true;
        r.choices = {256, 512, 1024, 2048, 4096};
        r.value = [this] { return res; };
        r.choose = [this](uint32_t v) { res = v; };
        table.push_back(r);
        Control p = r;
        p.label = std::string("PCF");
        p.key_names = std::string("P");
        p.keys = {GLFW_KEY_P};
        p.keys_back = {};
        p.repeats = false;
        p.choices = {1, 3, 5, 7};
        p.value = [this] { return pcf; };
        p.choose = [this](uint32_t v) { pcf = v; };
        table.push_back(p);
        Control a;
        a.kind = Control::Kind::action;
        a.label = std::string("reset");
        a.key_names = std::string("R");
        a.keys = {GLFW_KEY_R};
        a.act = [this] { ++resets; };
        table.push_back(a);
    }
    const Control* press(int key, bool repeat = false) {
        return press_key(table, key, repeat, [this](const std::string& m) { said = m; });
    }
};

TEST(ViewerControls, KeysDriveTheTable) {
    Fixture f;
    EXPECT_EQ(f.press(GLFW_KEY_H)->label, "hair");
    EXPECT_FALSE(f.hair);
    f.press(GLFW_KEY_H, true);  // a held key does not flicker a toggle
    EXPECT_FALSE(f.hair);
    f.press(GLFW_KEY_H);
    EXPECT_TRUE(f.hair);

    for (uint32_t expected : {5u, 7u, 1u, 3u}) {  // one key cycles
        f.press(GLFW_KEY_P);
        EXPECT_EQ(f.pcf, expected);
    }
    for (uint32_t expected : {2048u, 4096u, 4096u}) {  // a pair steps and stops at the ends, held or not
        f.press(GLFW_KEY_RIGHT_BRACKET, true);
        EXPECT_EQ(f.res, expected);
    }
    for (int i = 0; i < 6; ++i) f.press(GLFW_KEY_LEFT_BRACKET);
    EXPECT_EQ(f.res, 256u);
    f.res = 700;  // from the command line, not on the list: the next step up or down
    f.press(GLFW_KEY_RIGHT_BRACKET);
    EXPECT_EQ(f.res, 1024u);
    f.res = 700;
    f.press(GLFW_KEY_LEFT_BRACKET);
    EXPECT_EQ(f.res, 512u);

    f.press(GLFW_KEY_R);
    f.press(GLFW_KEY_R, true);  // actions are not repeated unless they say so
    EXPECT_EQ(f.resets, 1);

    EXPECT_EQ(f.press(GLFW_KEY_B)->label, "ray queries");
    EXPECT_FALSE(f.rq);
    EXPECT_EQ(f.said, "no ray queries on this device");
    EXPECT_EQ(f.press(GLFW_KEY_Z), nullptr);
}

TEST(ViewerControls, HelpNamesEveryKeyOnce) {
    Fixture f;
    const std::string help = keys_help(f.table, "mouse\n");
    EXPECT_EQ(help.rfind("mouse\n", 0), 0u);
    for (const Control& c : f.table) {
        const std::string row = c.key_names + std::string(10 - c.key_names.size(), ' ') + c.label;
        EXPECT_NE(help.find(row), std::string::npos) << row << "\n" << help;
    }
}

}  // namespace
}  // namespace ff::view
