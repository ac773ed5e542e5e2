// The comparison sheet of `candela compare` (app/compare_command.cpp): an 8-bit sRGB canvas with
// images in a grid, text set in a TrueType font (stb_truetype; DejaVu Sans from Debian's
// fonts-dejavu-core by default) and the false-colour scale of the error maps.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace candela::app {

struct Rgb8 {
    uint8_t r = 0, g = 0, b = 0;
};

struct Canvas {
    Canvas(int w, int h, Rgb8 background);
    int width, height;
    std::vector<uint8_t> rgb;  // width·height·3, row 0 at the top

    void fill(int x, int y, int w, int h, Rgb8 c);
    // An 8-bit RGB image of w × h pixels with its top-left corner at (x, y), clipped to the canvas.
    void blit(int x, int y, int w, int h, const std::vector<uint8_t>& image);
};

// A TrueType font. Throws candela::Error naming the file when it is missing or not a font.
class Font {
public:
    static Font load(const std::string& path);
    Font(Font&&) noexcept;
    ~Font();

    // Draws UTF-8 `text` at pixel height `px` from x with its baseline at y (coverage blended
    // over the canvas); returns the advance in pixels.
    float draw(Canvas& canvas, float x, float baseline, float px, std::string_view text,
               Rgb8 colour) const;
    float width(std::string_view text, float px) const;
    float ascent(float px) const;  // above the baseline, pixels

private:
    struct Impl;
    explicit Font(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

// What the sheet shows: one cell per image, each an image with a label above it and a caption
// under it, and (for a method) its error map with a few lines of figures; the reference's cell
// shows the error maps' colour scale in place of an error map.
struct SheetCell {
    std::string label;                 // e.g. "phong"
    std::string caption;               // e.g. "0.12 s"
    std::vector<uint8_t> image;        // width × height RGB8
    std::vector<uint8_t> error;        // width × height RGB8; empty: the scale goes here
    std::vector<std::string> figures;  // lines under the error map
};

struct SheetLayout {
    std::string title;
    std::vector<std::string> subtitle;  // lines under the title
    int image_width = 0, image_height = 0;
    std::vector<SheetCell> cells;
    int columns = 5;                       // cells per row at most
    std::string scale_label;               // above the colour bar, e.g. "LDR-FLIP error"
    std::vector<std::string> scale_notes;  // lines under it
};

// Lays the sheet out: margins, the title, a grid of equal cells (as wide as the widest caption
// needs, at least the image), the colour bar (magma over [0, 1], ticks 0, 0.25, …, 1).
Canvas compose_sheet(const SheetLayout& layout, const Font& regular, const Font& bold);

}  // namespace candela::app
