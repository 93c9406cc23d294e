#include "controls.h"

#include <algorithm>
#include <cstdio>

#include <imgui.h>

namespace ff::view {

namespace {

bool is_enabled(const Control& c) { return !c.enabled || c.enabled(); }

std::string with_keys(const Control& c) { return c.key_names.empty() ? c.label : c.label + " (" + c.key_names + ")"; }

void step_choice(const Control& c, bool forward) {
    const uint32_t v = c.value();
    auto it = std::find(c.choices.begin(), c.choices.end(), v);
    if (c.keys_back.empty()) {  // one key: cycle
        if (it == c.choices.end() || it + 1 == c.choices.end()) c.choose(c.choices.front());
        else c.choose(*(it + 1));
        return;
    }
    if (it == c.choices.end()) {  // a value from the command line that is not on the list: the nearest step
        auto up = std::upper_bound(c.choices.begin(), c.choices.end(), v);
        if (forward && up != c.choices.end()) c.choose(*up);
        else if (!forward && up != c.choices.begin()) c.choose(*(up - 1));
        return;
    }
    if (forward && it + 1 != c.choices.end()) c.choose(*(it + 1));
    if (!forward && it != c.choices.begin()) c.choose(*(it - 1));
}

}  // namespace

const Control* press_key(const std::vector<Control>& table, int key, bool repeat,
                         const std::function<void(const std::string&)>& say) {
    for (const Control& c : table) {
        const bool fwd = std::find(c.keys.begin(), c.keys.end(), key) != c.keys.end();
        const bool back = std::find(c.keys_back.begin(), c.keys_back.end(), key) != c.keys_back.end();
        if (!fwd && !back) continue;
        if (repeat && !c.repeats) return &c;
        if (!is_enabled(c)) {
            if (say && c.why_disabled) say(c.why_disabled());
            return &c;
        }
        switch (c.kind) {
            case Control::Kind::toggle: c.set(!c.get()); break;
            case Control::Kind::choice: step_choice(c, fwd); break;
            case Control::Kind::action: c.act(); break;
        }
        return &c;
    }
    return nullptr;
}

void draw_controls(const std::vector<Control>& table) {
    bool first = true;
    for (const Control& c : table) {
        if (!c.in_panel) continue;
        if (c.same_line && !first) ImGui::SameLine();
        first = false;
        ImGui::BeginDisabled(!is_enabled(c));
        const std::string label = with_keys(c);
        switch (c.kind) {
            case Control::Kind::toggle: {
                bool v = c.get();
                if (ImGui::Checkbox(label.c_str(), &v)) c.set(v);
                break;
            }
            case Control::Kind::choice: {
                const uint32_t v = c.value();
                ImGui::SetNextItemWidth(90.0f);
                if (ImGui::BeginCombo(label.c_str(), std::to_string(v).c_str())) {
                    for (uint32_t choice : c.choices)
                        if (ImGui::Selectable(std::to_string(choice).c_str(), choice == v) && choice != v)
                            c.choose(choice);
                    ImGui::EndCombo();
                }
                break;
            }
            case Control::Kind::action:
                if (ImGui::Button(label.c_str())) c.act();
                break;
        }
        ImGui::EndDisabled();
    }
}

std::string keys_help(const std::vector<Control>& table, const std::string& mouse_help) {
    std::string out = mouse_help;
    for (const Control& c : table) {
        if (c.key_names.empty()) continue;
        char line[160];
        std::snprintf(line, sizeof line, "  %-9s %s\n", c.key_names.c_str(), c.label.c_str());
        out += line;
    }
    return out;
}

}  // namespace ff::view
