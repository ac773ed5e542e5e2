// Where things are in a JSON text, for error messages: line:column of a byte offset, and the
// offsets of every key and value by the path messages name them by (nlohmann::json keeps none).
#pragma once

#include <cstddef>
#include <string>
#include <unordered_map>
#include <vector>

namespace candela::io {

// Line starts of a text, to turn a byte offset into a 1-based line and (UTF-8 character) column.
// Keeps a reference to `text`, which must outlive it.
class LineMap {
public:
    explicit LineMap(const std::string& text);
    // Offsets past the end are clamped to it.
    void locate(size_t offset, int* line, int* col) const;

private:
    const std::string& text_;
    std::vector<size_t> starts_;
};

// Byte offsets of every key and value in a (syntactically valid) JSON text, keyed by the path
// used in messages: `camera.fov`, `shapes[2].transform[0].rotate.axis`; the root's path is "".
class PositionIndex {
public:
    struct Pos {
        size_t key = std::string::npos;    // the opening quote of the key; npos for elements
        size_t value = std::string::npos;  // the first character of the value
    };

    // Scans `text` once, after nlohmann has validated it. Throws Error (in `file`, located by
    // `lines`) on a duplicate key or on nesting deeper than 256 levels, and nothing else.
    PositionIndex(const std::string& text, const std::string& file, const LineMap& lines);
    // {npos, npos} for a path not in the text.
    Pos find(const std::string& path) const;

private:
    std::unordered_map<std::string, Pos> index_;
};

}  // namespace candela::io
