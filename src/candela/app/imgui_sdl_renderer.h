// Dear ImGui's draw lists drawn with SDL_RenderGeometryRaw (SDL ≥ 2.0.18) on the viewer's
// software SDL_Renderer: no OpenGL context, so the panel works wherever the viewer does (Xvfb, X
// forwarding). Debian's libimgui-dev 1.86 ships the SDL2 platform backend (events, the mouse)
// compiled in libimgui.a, but its SDL_Renderer backend only as a header; this is that backend's
// job, after imgui_impl_sdlrenderer.cpp: one font-atlas texture, then each draw command's
// triangles, clipped to its clip rectangle.
#pragma once

struct SDL_Renderer;
struct SDL_Texture;
struct ImDrawData;

namespace candela::app {

class ImGuiSdlRenderer {
public:
    // Builds the font atlas of the current ImGui context into a texture of `renderer`.
    explicit ImGuiSdlRenderer(SDL_Renderer* renderer);
    ~ImGuiSdlRenderer();
    ImGuiSdlRenderer(const ImGuiSdlRenderer&) = delete;
    ImGuiSdlRenderer& operator=(const ImGuiSdlRenderer&) = delete;

    // Draws the frame's lists over what the renderer holds; restores its clip rectangle.
    void render(const ImDrawData* draw_data);

private:
    SDL_Renderer* renderer_;
    SDL_Texture* font_ = nullptr;
};

}  // namespace candela::app
