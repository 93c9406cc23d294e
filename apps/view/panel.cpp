// What the window draws over the picture: the refinement state in the corner, the panel (the frame's numbers
// and the control table), and the title bar.
#include <cstdio>

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>

#include "viewer.h"

namespace ff::view {

void Viewer::draw_panel() {
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    // What is on screen, in the corner, even with the panel hidden: the viewer's refinement state.
    const RenderWorker::Activity act = worker_->activity();
    {
        std::string what = !started_ ? "loading the scene" : !have_shown_ ? "first frame" : quality_name(shown_.quality);
        if (have_shown_ && shown_.version != version_) what += " (old view)";
        if (act.busy) {
            char buf[96];
            std::snprintf(buf, sizeof buf, "  | rendering %s: %s %.1f s", quality_name(act.quality), act.pass.c_str(),
                          now_s() - act.since_s);
            what += buf;
        }
        VkExtent2D e = swapchain_->extent();
        ImGui::SetNextWindowPos(ImVec2(6.0f, float(e.height) - 6.0f), ImGuiCond_Always, ImVec2(0.0f, 1.0f));
        ImGui::SetNextWindowBgAlpha(0.5f);
        ImGui::Begin("##state", nullptr,
                     ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoInputs |
                         ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav);
        ImGui::TextUnformatted(what.c_str());
        ImGui::End();
    }
    if (panel_) {
        ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowBgAlpha(0.75f);
        ImGui::Begin("filiform", &panel_, ImGuiWindowFlags_AlwaysAutoResize);
        ImGui::TextUnformatted(opt_.scene_path.empty() ? "built-in default scene" : opt_.scene_path.c_str());
        ImGui::Text("%s", device_.empty() ? "(starting the device)" : device_.c_str());
        if (!scene_error_.empty()) {
            ImGui::PushTextWrapPos(420.0f);
            ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.35f, 1.0f), "scene not reloaded: %s", scene_error_.c_str());
            ImGui::PopTextWrapPos();
        }
        ImGui::Separator();
        const FrameStats& s = shown_stats_;
        if (have_shown_) {
            ImGui::Text("shown: %s %ux%u, %s", quality_name(shown_.quality), s.width, s.height, s.surface_path.c_str());
            ImGui::Text("frame %.1f ms (GPU %.1f ms)", s.wall_ms, s.gpu_ms);
            if (ImGui::BeginTable("passes", 2, ImGuiTableFlags_SizingFixedFit)) {
                for (auto& [name, ms] : s.passes) {
                    ImGui::TableNextRow();
                    ImGui::TableNextColumn();
                    ImGui::TextUnformatted(name.c_str());
                    ImGui::TableNextColumn();
                    ImGui::Text("%8.2f ms", ms);
                }
                ImGui::EndTable();
            }
            ImGui::Text("%llu triangles, %llu strands, %llu segments", (unsigned long long)s.triangles,
                        (unsigned long long)s.strands, (unsigned long long)s.segments);
            if (settings_.lod)
                ImGui::Text("lod: %llu strands / %llu segments drawn, %llu culled, %llu thinned, %llu simplified",
                            (unsigned long long)s.lod_strands, (unsigned long long)s.lod_segments,
                            (unsigned long long)s.lod_culled, (unsigned long long)s.lod_thinned,
                            (unsigned long long)s.lod_simplified);
            ImGui::Text("pixel overflow %llu, pool overflow %llu", (unsigned long long)s.pixel_overflow,
                        (unsigned long long)s.pool_overflow);
            if (last_full_version_ != ~0ull && shown_.quality == Quality::preview)
                ImGui::Text("last full frame %.0f ms", last_full_stats_.wall_ms);
        }
        ImGui::Separator();
        draw_controls(controls_);
        if (!status_.empty()) {
            ImGui::PushTextWrapPos(420.0f);
            if (status_is_error_) ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.35f, 1.0f), "%s", status_.c_str());
            else ImGui::TextDisabled("%s", status_.c_str());
            ImGui::PopTextWrapPos();
        }
        if (help_) {
            ImGui::Separator();
            ImGui::TextUnformatted(help_text_.c_str());
        } else {
            ImGui::TextDisabled("? keys, Tab hides this panel");
        }
        ImGui::End();
    }
    ImGui::Render();
}

void Viewer::update_title() {
    std::string title = "filiform-view: " + (opt_.scene_path.empty() ? std::string("default scene") : opt_.scene_path);
    if (last_full_version_ != ~0ull) {
        char buf[160];
        const FrameStats& s = last_full_stats_;
        std::snprintf(buf, sizeof buf, "  %ux%u %.0f ms", s.width, s.height, s.wall_ms);
        title += buf;
    }
    if (!scene_error_.empty()) title += "  [scene error: " + scene_error_ + "]";
    glfwSetWindowTitle(window_, title.c_str());
}

}  // namespace ff::view
