#include "candela/app/view_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "candela/app/commands.h"

namespace candela::app {

const char* const kToneMapNames[4] = {"clamp", "reinhard", "aces", "filmic"};

namespace {

float max3(Vec3f v) { return std::max({v.x, v.y, v.z}); }

// The light's colour and intensity: an area light's emission, the others' diffuse term (the I
// of DESIGN.md's light units), split into its largest component and the colour it scales.
void light_colour(const scene::Light& l, Vec3f* colour, float* intensity) {
    const Vec3f c = l.type == scene::LightType::kArea ? l.emission : l.diffuse;
    *intensity = max3(c);
    *colour = *intensity > 0 ? c / *intensity : Vec3f{1, 1, 1};
}

// Sets them back; the specular term (and an area light's GL stand-in colours) follow the
// intensity in proportion.
void set_light_colour(scene::Light& l, Vec3f colour, float intensity) {
    Vec3f old_c;
    float old_i;
    light_colour(l, &old_c, &old_i);
    const float ratio = old_i > 0 ? intensity / old_i : 1;
    if (l.type == scene::LightType::kArea) {
        l.emission = colour * intensity;
        l.diffuse = l.diffuse * ratio;
    } else {
        l.diffuse = colour * intensity;
    }
    l.specular = old_i > 0 ? l.specular * ratio : colour * intensity;
}

void figures_section(const ViewControls& c, const ViewFigures& f) {
    ImGui::Text("%s: %.1f ms/frame, %.1f frames/s", c.method.c_str(), f.frame_ms, f.fps);
    if (f.rays_per_s > 0) ImGui::Text("%.2f M camera rays/s", f.rays_per_s * 1e-6);
    ImGui::Text("%d / %d spp, %.1f s", f.spp, c.target_spp, f.seconds);
    if (f.preview_scale > 1) ImGui::Text("moving: 1/%d resolution", f.preview_scale);
}

}  // namespace

PanelResult draw_panel(ViewScene& view, ViewControls& c, const ViewFigures& f) {
    PanelResult r;
    const scene::Scene& s = view.scene();
    ImGui::SetNextWindowPos(ImVec2(4, 4), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(300, 0), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowBgAlpha(0.8f);
    if (!ImGui::Begin("candela (Tab hides)")) {
        ImGui::End();
        return r;
    }
    ImGui::PushItemWidth(170);
    figures_section(c, f);

    // The method and the local model's highlight.
    int m = 0;
    while (m < 8 && c.method != kViewKeyMethods[m]) ++m;
    if (ImGui::BeginCombo("method", c.method.c_str())) {
        for (int i = 0; i < 8; ++i)
            if (ImGui::Selectable(kViewKeyMethods[i], i == m) && i != m) {
                c.method = kViewKeyMethods[i];
                r.restart = true;
            }
        ImGui::EndCombo();
    }
    int hl = s.settings.highlight == scene::Highlight::kPhong ? 1 : 0;
    const char* highlights[] = {"Blinn-Phong (N.H)", "Phong (R.V)"};
    if (ImGui::Combo("highlight", &hl, highlights, 2))
        view.set_highlight(hl ? scene::Highlight::kPhong : scene::Highlight::kBlinnPhong);
    bool fog = view.fog();
    if (ImGui::Checkbox("fog (f)", &fog)) {
        const float d = length(s.camera.look_at - s.camera.position);
        view.set_fog(fog, 0.5f * d, 2 * d);
    }
    if (ImGui::SliderInt("spp", &c.target_spp, 1, 1024, "%d", ImGuiSliderFlags_Logarithmic))
        r.restart = true;
    if (ImGui::SliderFloat("exposure", &c.exposure, 1.0f / 64, 64, "%.3f",
                           ImGuiSliderFlags_Logarithmic))
        r.retone = true;
    int tm = static_cast<int>(c.tonemap);
    if (ImGui::Combo("tone map", &tm, kToneMapNames, 4)) {
        c.tonemap = static_cast<film::ToneMap>(tm);
        r.retone = true;
    }

    // The light.
    if (!s.lights.empty() && ImGui::CollapsingHeader("light", ImGuiTreeNodeFlags_DefaultOpen)) {
        c.light = std::clamp(c.light, 0, static_cast<int>(s.lights.size()) - 1);
        char label[64];
        std::snprintf(label, sizeof label, "%d: %s", c.light,
                      scene::light_type_name(s.lights[c.light].type));
        if (ImGui::BeginCombo("which", label)) {
            for (int i = 0; i < static_cast<int>(s.lights.size()); ++i) {
                std::snprintf(label, sizeof label, "%d: %s", i,
                              scene::light_type_name(s.lights[i].type));
                if (ImGui::Selectable(label, i == c.light)) c.light = i;
            }
            ImGui::EndCombo();
        }
        scene::Light l = s.lights[size_t(c.light)];
        bool changed = false;
        if (l.type == scene::LightType::kDirectional)
            changed |= ImGui::DragFloat3("direction", &l.direction.x, 0.01f);
        else
            changed |= ImGui::DragFloat3("position", &l.position.x, 0.05f);
        Vec3f colour;
        float intensity;
        light_colour(l, &colour, &intensity);
        const bool col = ImGui::ColorEdit3("colour", &colour.x, ImGuiColorEditFlags_Float);
        const bool in = ImGui::DragFloat("intensity", &intensity, 0.01f * std::max(intensity, 1.0f),
                                         0, 1e6f, "%.3f");
        if (col || in) {
            set_light_colour(l, colour, std::max(intensity, 0.0f));
            changed = true;
        }
        ImGui::Checkbox("drag the light (l)", &c.light_drag);
        if (changed) view.set_light(c.light, l);
    }

    // The material.
    if (!s.materials.empty() &&
        ImGui::CollapsingHeader("material", ImGuiTreeNodeFlags_DefaultOpen)) {
        c.material = std::clamp(c.material, 0, static_cast<int>(s.materials.size()) - 1);
        auto name = [&](int i) {
            const std::string& n = s.materials[size_t(i)].name;
            return std::to_string(i) + ": " + (n.empty() ? "(unnamed)" : n);
        };
        if (ImGui::BeginCombo("which##material", name(c.material).c_str())) {
            for (int i = 0; i < static_cast<int>(s.materials.size()); ++i)
                if (ImGui::Selectable(name(i).c_str(), i == c.material)) c.material = i;
            ImGui::EndCombo();
        }
        scene::Material mat = s.materials[size_t(c.material)];
        bool changed = false;
        changed |= ImGui::ColorEdit3("kd", &mat.kd.x, ImGuiColorEditFlags_Float);
        changed |= ImGui::ColorEdit3("ks", &mat.ks.x, ImGuiColorEditFlags_Float);
        changed |= ImGui::SliderFloat("shininess", &mat.shininess, 0, 128);
        changed |= ImGui::SliderFloat("roughness", &mat.roughness, 0, 1);
        if (changed) view.set_material(c.material, mat);
    }
    ImGui::PopItemWidth();
    ImGui::TextDisabled("h: help");
    ImGui::End();
    return r;
}

void draw_help_overlay(const char* help) {
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.5f),
                            ImGuiCond_Always, ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowBgAlpha(0.85f);
    ImGui::Begin("help (h hides)", nullptr,
                 ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse |
                     ImGuiWindowFlags_NoSavedSettings);
    ImGui::TextUnformatted(help);
    ImGui::End();
}

}  // namespace candela::app
