#include "candela/app/sheet.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

#include "candela/core/error.h"
#include "candela/film/flip.h"

#define STB_TRUETYPE_IMPLEMENTATION
#define STBTT_STATIC
#include <stb/stb_truetype.h>

namespace candela::app {

Canvas::Canvas(int w, int h, Rgb8 background) : width(w), height(h), rgb(size_t(w) * h * 3) {
    fill(0, 0, w, h, background);
}

void Canvas::fill(int x, int y, int w, int h, Rgb8 c) {
    for (int j = std::max(0, y); j < std::min(height, y + h); ++j)
        for (int i = std::max(0, x); i < std::min(width, x + w); ++i) {
            uint8_t* p = &rgb[(size_t(j) * width + i) * 3];
            p[0] = c.r;
            p[1] = c.g;
            p[2] = c.b;
        }
}

void Canvas::blit(int x, int y, int w, int h, const std::vector<uint8_t>& image) {
    if (image.size() != size_t(w) * h * 3) throw Error("sheet: an image of the wrong size");
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const int cx = x + i, cy = y + j;
            if (cx < 0 || cy < 0 || cx >= width || cy >= height) continue;
            std::copy_n(&image[(size_t(j) * w + i) * 3], 3, &rgb[(size_t(cy) * width + cx) * 3]);
        }
}

struct Font::Impl {
    std::vector<unsigned char> data;
    stbtt_fontinfo info{};
};

Font::Font(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Font::Font(Font&&) noexcept = default;
Font::~Font() = default;

Font Font::load(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw Error(path +
                    ": cannot open the font (install Debian's fonts-dejavu-core, which "
                    "scripts/setup.sh does, or pass --font FILE.ttf)");
    auto impl = std::make_unique<Impl>();
    impl->data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    const int offset = stbtt_GetFontOffsetForIndex(impl->data.data(), 0);
    if (impl->data.size() < 12 || offset < 0 ||
        !stbtt_InitFont(&impl->info, impl->data.data(), offset))
        throw Error(path + ": not a TrueType font");
    return Font(std::move(impl));
}

namespace {

// The next code point of UTF-8 text (U+FFFD for a malformed sequence).
uint32_t next_code_point(std::string_view s, size_t* i) {
    const auto b = static_cast<unsigned char>(s[(*i)++]);
    int extra = b < 0x80 ? 0 : (b >> 5) == 6 ? 1 : (b >> 4) == 14 ? 2 : (b >> 3) == 30 ? 3 : -1;
    if (extra < 0) return 0xFFFD;
    uint32_t cp = extra == 0 ? b : b & (0x3F >> extra);
    for (int k = 0; k < extra; ++k) {
        if (*i >= s.size() || (static_cast<unsigned char>(s[*i]) >> 6) != 2) return 0xFFFD;
        cp = (cp << 6) | (static_cast<unsigned char>(s[(*i)++]) & 0x3F);
    }
    return cp;
}

}  // namespace

float Font::draw(Canvas& canvas, float x, float baseline, float px, std::string_view text,
                 Rgb8 colour) const {
    const stbtt_fontinfo& info = impl_->info;
    const float scale = stbtt_ScaleForPixelHeight(&info, px);
    const float x0 = x;
    const int base = int(std::lround(baseline));
    for (size_t i = 0; i < text.size();) {
        const uint32_t cp = next_code_point(text, &i);
        int advance = 0, lsb = 0;
        stbtt_GetCodepointHMetrics(&info, int(cp), &advance, &lsb);
        const float ix = std::floor(x), shift = x - ix;
        int w = 0, h = 0, xoff = 0, yoff = 0;
        unsigned char* bitmap = stbtt_GetCodepointBitmapSubpixel(&info, scale, scale, shift, 0,
                                                                 int(cp), &w, &h, &xoff, &yoff);
        for (int j = 0; j < h; ++j)
            for (int k = 0; k < w; ++k) {
                const int cx = int(ix) + xoff + k, cy = base + yoff + j;
                if (cx < 0 || cy < 0 || cx >= canvas.width || cy >= canvas.height) continue;
                const int a = bitmap[j * w + k];
                uint8_t* p = &canvas.rgb[(size_t(cy) * canvas.width + cx) * 3];
                const uint8_t c[3] = {colour.r, colour.g, colour.b};
                for (int ch = 0; ch < 3; ++ch)
                    p[ch] = uint8_t((c[ch] * a + p[ch] * (255 - a) + 127) / 255);
            }
        stbtt_FreeBitmap(bitmap, nullptr);
        x += advance * scale;
        if (i < text.size()) {
            size_t j = i;
            x += scale *
                 stbtt_GetCodepointKernAdvance(&info, int(cp), int(next_code_point(text, &j)));
        }
    }
    return x - x0;
}

float Font::width(std::string_view text, float px) const {
    const stbtt_fontinfo& info = impl_->info;
    const float scale = stbtt_ScaleForPixelHeight(&info, px);
    float x = 0;
    for (size_t i = 0; i < text.size();) {
        const uint32_t cp = next_code_point(text, &i);
        int advance = 0, lsb = 0;
        stbtt_GetCodepointHMetrics(&info, int(cp), &advance, &lsb);
        x += advance * scale;
        if (i < text.size()) {
            size_t j = i;
            x += scale *
                 stbtt_GetCodepointKernAdvance(&info, int(cp), int(next_code_point(text, &j)));
        }
    }
    return x;
}

float Font::ascent(float px) const {
    int ascent = 0, descent = 0, gap = 0;
    stbtt_GetFontVMetrics(&impl_->info, &ascent, &descent, &gap);
    return ascent * stbtt_ScaleForPixelHeight(&impl_->info, px);
}

namespace {

constexpr Rgb8 kBackground{250, 250, 248}, kInk{28, 28, 32}, kMuted{96, 96, 104},
    kFrame{200, 200, 204};
constexpr int kMargin = 24, kGap = 18;
constexpr float kTitlePx = 22, kSubtitlePx = 13, kLabelPx = 15, kTextPx = 12;

int line_height(float px) { return int(std::ceil(px * 1.3f)); }

// A 1-pixel frame around an image, so that black renders stand apart from each other.
void frame(Canvas& c, int x, int y, int w, int h) {
    c.fill(x - 1, y - 1, w + 2, 1, kFrame);
    c.fill(x - 1, y + h, w + 2, 1, kFrame);
    c.fill(x - 1, y, 1, h, kFrame);
    c.fill(x + w, y, 1, h, kFrame);
}

}  // namespace

Canvas compose_sheet(const SheetLayout& L, const Font& regular, const Font& bold) {
    const int iw = L.image_width, ih = L.image_height;
    if (iw < 1 || ih < 1 || L.cells.empty()) throw Error("sheet: nothing to lay out");
    // A cell is as wide as its widest line needs, at least the image.
    float widest = float(iw);
    for (const SheetCell& c : L.cells) {
        widest = std::max(widest, bold.width(c.label, kLabelPx));
        widest = std::max(widest, regular.width(c.caption, kTextPx));
        for (const std::string& f : c.figures) widest = std::max(widest, regular.width(f, kTextPx));
    }
    const int cell_w = std::max(int(std::ceil(widest)), 150);
    size_t figure_lines = 0;
    for (const SheetCell& c : L.cells) figure_lines = std::max(figure_lines, c.figures.size());
    const int columns = std::max(1, std::min(L.columns, int(L.cells.size())));
    const int rows = int((L.cells.size() + columns - 1) / columns);
    const int label_h = line_height(kLabelPx), text_h = line_height(kTextPx);
    // label, image, caption, error map, figures
    const int cell_h = label_h + ih + 4 + text_h + 6 + ih + 4 + int(figure_lines) * text_h;

    const int header_h =
        line_height(kTitlePx) + int(L.subtitle.size()) * line_height(kSubtitlePx) + 10;
    float title_w = bold.width(L.title, kTitlePx);
    for (const std::string& s : L.subtitle)
        title_w = std::max(title_w, regular.width(s, kSubtitlePx));
    const int grid_w = columns * cell_w + (columns - 1) * kGap;
    const int width = 2 * kMargin + std::max(grid_w, int(std::ceil(title_w)));
    const int height = kMargin + header_h + rows * cell_h + (rows - 1) * kGap + kMargin;
    Canvas canvas(width, height, kBackground);

    float y = kMargin + bold.ascent(kTitlePx);
    bold.draw(canvas, kMargin, y, kTitlePx, L.title, kInk);
    y += line_height(kTitlePx) * 0.15f;
    for (const std::string& s : L.subtitle) {
        y += line_height(kSubtitlePx);
        regular.draw(canvas, kMargin, y, kSubtitlePx, s, kMuted);
    }

    const int grid_y = kMargin + header_h;
    for (size_t k = 0; k < L.cells.size(); ++k) {
        const SheetCell& c = L.cells[k];
        const int cx = kMargin + int(k % columns) * (cell_w + kGap);
        const int cy = grid_y + int(k / columns) * (cell_h + kGap);
        const int ix = cx + (cell_w - iw) / 2;  // images centred in their cells
        float ty = cy + bold.ascent(kLabelPx);
        bold.draw(canvas, ix, ty, kLabelPx, c.label, kInk);
        int yy = cy + label_h;
        canvas.blit(ix, yy, iw, ih, c.image);
        frame(canvas, ix, yy, iw, ih);
        yy += ih + 4;
        regular.draw(canvas, ix, yy + regular.ascent(kTextPx), kTextPx, c.caption, kMuted);
        yy += text_h + 6;
        if (!c.error.empty()) {
            canvas.blit(ix, yy, iw, ih, c.error);
            frame(canvas, ix, yy, iw, ih);
            yy += ih + 4;
            for (const std::string& f : c.figures) {
                regular.draw(canvas, ix, yy + regular.ascent(kTextPx), kTextPx, f, kInk);
                yy += text_h;
            }
            continue;
        }
        // The colour scale of every error map, in the reference's cell: its label, the bar
        // (magma over [0, 1]), its ticks, then the notes.
        const int bar_w = std::max(iw, cell_w - (ix - cx)), bar_h = 14;
        float sy = yy + bold.ascent(kTextPx);
        bold.draw(canvas, ix, sy, kTextPx, L.scale_label, kInk);
        int by = yy + text_h + 2;
        for (int i = 0; i < bar_w; ++i) {
            const Vec3f m = film::magma(float(i) / float(bar_w - 1));
            canvas.fill(ix + i, by, 1, bar_h,
                        {uint8_t(std::lround(m.x * 255)), uint8_t(std::lround(m.y * 255)),
                         uint8_t(std::lround(m.z * 255))});
        }
        frame(canvas, ix, by, bar_w, bar_h);
        by += bar_h + 2;
        const char* ticks[] = {"0", "0.25", "0.5", "0.75", "1"};
        for (int t = 0; t < 5; ++t) {
            const int tx = ix + int(std::lround(t * (bar_w - 1) / 4.0));
            canvas.fill(tx, by - 2, 1, 4, kInk);
            const float tw = regular.width(ticks[t], kTextPx - 1);
            const float lx = std::clamp(tx - tw / 2, float(ix), float(ix + bar_w) - tw);
            regular.draw(canvas, lx, by + 3 + regular.ascent(kTextPx - 1), kTextPx - 1, ticks[t],
                         kInk);
        }
        yy = by + 4 + text_h;
        for (const std::string& n : L.scale_notes) {
            regular.draw(canvas, ix, yy + regular.ascent(kTextPx - 1), kTextPx - 1, n, kMuted);
            yy += line_height(kTextPx - 1);
        }
    }
    return canvas;
}

}  // namespace candela::app
