#include "candela/app/imgui_sdl_renderer.h"

#include <SDL.h>
#include <imgui.h>

#include <algorithm>
#include <cstddef>
#include <string>

#include "candela/core/error.h"

namespace candela::app {

ImGuiSdlRenderer::ImGuiSdlRenderer(SDL_Renderer* renderer) : renderer_(renderer) {
    ImGuiIO& io = ImGui::GetIO();
    io.BackendRendererName = "candela_sdl_renderer";
    io.BackendFlags |= ImGuiBackendFlags_RendererHasVtxOffset;  // 16-bit indices, large lists
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
    // RGBA bytes in memory: SDL's ABGR8888 on a little-endian machine, RGBA32 on any.
    font_ = SDL_CreateTexture(renderer_, SDL_PIXELFORMAT_RGBA32, SDL_TEXTUREACCESS_STATIC, w, h);
    if (!font_) throw Error(std::string("view: the panel's font texture: ") + SDL_GetError());
    SDL_UpdateTexture(font_, nullptr, pixels, 4 * w);
    SDL_SetTextureBlendMode(font_, SDL_BLENDMODE_BLEND);
    SDL_SetTextureScaleMode(font_, SDL_ScaleModeLinear);
    io.Fonts->SetTexID(static_cast<ImTextureID>(font_));
}

ImGuiSdlRenderer::~ImGuiSdlRenderer() {
    ImGui::GetIO().Fonts->SetTexID(nullptr);
    if (font_) SDL_DestroyTexture(font_);
}

void ImGuiSdlRenderer::render(const ImDrawData* draw) {
    const SDL_bool had_clip = SDL_RenderIsClipEnabled(renderer_);
    SDL_Rect old_clip;
    SDL_RenderGetClipRect(renderer_, &old_clip);
    const ImVec2 off = draw->DisplayPos;
    for (int n = 0; n < draw->CmdListsCount; ++n) {
        const ImDrawList* list = draw->CmdLists[n];
        const ImDrawVert* vtx = list->VtxBuffer.Data;
        const ImDrawIdx* idx = list->IdxBuffer.Data;
        for (const ImDrawCmd& cmd : list->CmdBuffer) {
            if (cmd.UserCallback) {
                if (cmd.UserCallback != ImDrawCallback_ResetRenderState) cmd.UserCallback(list, &cmd);
                continue;
            }
            const float x0 = std::max(cmd.ClipRect.x - off.x, 0.0f);
            const float y0 = std::max(cmd.ClipRect.y - off.y, 0.0f);
            const float x1 = std::min(cmd.ClipRect.z - off.x, draw->DisplaySize.x);
            const float y1 = std::min(cmd.ClipRect.w - off.y, draw->DisplaySize.y);
            if (x1 <= x0 || y1 <= y0) continue;
            const SDL_Rect clip{int(x0), int(y0), int(x1 - x0), int(y1 - y0)};
            SDL_RenderSetClipRect(renderer_, &clip);
            const ImDrawVert* first = vtx + cmd.VtxOffset;
            const char* base = reinterpret_cast<const char*>(first);
            // ImDrawVert's colour is RGBA bytes in memory, the layout of SDL_Color.
            SDL_RenderGeometryRaw(
                renderer_, static_cast<SDL_Texture*>(cmd.GetTexID()),
                reinterpret_cast<const float*>(base + offsetof(ImDrawVert, pos)), sizeof(ImDrawVert),
                reinterpret_cast<const SDL_Color*>(base + offsetof(ImDrawVert, col)),
                sizeof(ImDrawVert),
                reinterpret_cast<const float*>(base + offsetof(ImDrawVert, uv)), sizeof(ImDrawVert),
                list->VtxBuffer.Size - int(cmd.VtxOffset), idx + cmd.IdxOffset, int(cmd.ElemCount),
                sizeof(ImDrawIdx));
        }
    }
    SDL_RenderSetClipRect(renderer_, had_clip ? &old_clip : nullptr);
}

}  // namespace candela::app
