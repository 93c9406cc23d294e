// The viewer's controls, each written once: a table whose rows drive both the keyboard and the panel, and
// print the key help. A row is a toggle (a checkbox), a choice among values (a combo box; its key steps
// through them) or an action (a button).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace ff::view {

struct Control {
    enum class Kind { toggle, choice, action };
    Kind kind = Kind::action;
    std::string label;          // the panel's text
    std::string key_names;      // for the help: "H", "[ ]", "F12 or C"
    std::vector<int> keys;      // GLFW keys: toggle, step a choice forward (wrapping unless keys_back), act
    std::vector<int> keys_back; // a choice's step back; with it, neither direction wraps
    bool repeats = false;       // also on key repeat (held keys)
    bool same_line = false;     // the panel puts it beside the row before
    bool in_panel = true;
    std::function<bool()> enabled;  // none: always; when false the key says why_disabled() and does nothing
    std::function<std::string()> why_disabled;
    // toggle
    std::function<bool()> get;
    std::function<void(bool)> set;
    // choice
    std::vector<uint32_t> choices;
    std::function<uint32_t()> value;
    std::function<void(uint32_t)> choose;
    // action
    std::function<void()> act;
};

// The control a key press selects (nullptr: none) and applies it. `say` gets the reason when the control is
// disabled.
const Control* press_key(const std::vector<Control>& table, int key, bool repeat,
                         const std::function<void(const std::string&)>& say);
// One row per control, in the panel (Dear ImGui; inside a window).
void draw_controls(const std::vector<Control>& table);
// "KEYS  label" lines for the terminal and the panel's help.
std::string keys_help(const std::vector<Control>& table, const std::string& mouse_help);

}  // namespace ff::view
