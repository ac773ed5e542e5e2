// The JSON position index: a small scanner that walks the text nlohmann has validated, recording
// where each key and value starts and rejecting duplicate keys and hostile nesting.

#include "candela/io/json_positions.h"

#include <algorithm>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string_view>

#include "candela/core/error.h"
#include "candela/core/excerpt.h"

namespace candela::io {

namespace {

constexpr size_t kNpos = std::string::npos;

class Scanner {
public:
    Scanner(const std::string& text, const std::string& file, const LineMap& lines)
        : text_(text), file_(file), lines_(lines) {}

    void run() {
        skip_ws();
        value("");
    }

    std::unordered_map<std::string, PositionIndex::Pos> index;

private:
    void skip_ws() {
        while (i_ < text_.size() &&
               (text_[i_] == ' ' || text_[i_] == '\t' || text_[i_] == '\n' || text_[i_] == '\r'))
            ++i_;
    }
    size_t skip_string() {  // at the opening quote; returns its offset
        size_t start = i_++;
        while (i_ < text_.size() && text_[i_] != '"') i_ += text_[i_] == '\\' ? 2 : 1;
        ++i_;
        return start;
    }
    void value(const std::string& path) {
        index[path].value = i_;
        // Scenes nest a few levels; a limit keeps hostile input from exhausting the stack.
        if (++depth_ > kMaxDepth) {
            int line, col;
            lines_.locate(i_, &line, &col);
            throw Error(file_, line, col,
                        "JSON nested deeper than " + std::to_string(kMaxDepth) + " levels");
        }
        struct Leave {
            int& d;
            ~Leave() { --d; }
        } leave{depth_};
        if (i_ >= text_.size()) return;
        char c = text_[i_];
        if (c == '{') {
            object(path);
        } else if (c == '[') {
            array(path);
        } else if (c == '"') {
            skip_string();
        } else {
            scalar();
        }
    }
    void scalar() {
        while (i_ < text_.size() && !std::strchr(",]} \t\r\n", text_[i_])) ++i_;
    }
    // The key whose opening quote is at k (the text is valid JSON: nlohmann has parsed it, so a
    // key without escapes is its bytes as they are).
    std::string decode_key(size_t k) const {
        const std::string_view raw = std::string_view(text_).substr(k + 1, i_ - k - 2);
        if (raw.find('\\') == std::string_view::npos) return std::string(raw);
        try {
            return nlohmann::json::parse(text_.substr(k, i_ - k)).get<std::string>();
        } catch (const nlohmann::json::exception&) {
            int line, col;
            lines_.locate(k, &line, &col);
            throw Error(file_, line, col, "malformed key");
        }
    }
    void object(const std::string& path) {
        ++i_;
        skip_ws();
        if (i_ < text_.size() && text_[i_] == '}') {
            ++i_;
            return;
        }
        while (i_ < text_.size()) {
            skip_ws();
            size_t k = skip_string();
            std::string key = decode_key(k);
            std::string child = path.empty() ? key : path + "." + key;
            auto [it, inserted] = index.try_emplace(child);
            if (!inserted && it->second.key != kNpos) {
                int line, col;
                lines_.locate(k, &line, &col);
                throw Error(file_, line, col,
                            "duplicate key \"" + excerpt(key) + "\"" +
                                (path.empty() ? std::string(" at the top level") : " in " + path));
            }
            it->second.key = k;
            skip_ws();
            ++i_;  // ':'
            skip_ws();
            value(child);
            skip_ws();
            if (i_ < text_.size() && text_[i_++] == '}') return;
        }
    }
    void array(const std::string& path) {
        ++i_;
        skip_ws();
        if (i_ < text_.size() && text_[i_] == ']') {
            ++i_;
            return;
        }
        for (size_t n = 0; i_ < text_.size(); ++n) {
            skip_ws();
            value(path + "[" + std::to_string(n) + "]");
            skip_ws();
            if (i_ < text_.size() && text_[i_++] == ']') return;
        }
    }

    const std::string& text_;
    const std::string& file_;
    const LineMap& lines_;
    static constexpr int kMaxDepth = 256;
    size_t i_ = 0;
    int depth_ = 0;
};

}  // namespace

LineMap::LineMap(const std::string& text) : text_(text) {
    starts_.push_back(0);
    for (size_t i = 0; i < text.size(); ++i)
        if (text[i] == '\n') starts_.push_back(i + 1);
}

void LineMap::locate(size_t offset, int* line, int* col) const {
    offset = std::min(offset, text_.size());
    auto it = std::upper_bound(starts_.begin(), starts_.end(), offset);
    size_t l = static_cast<size_t>(it - starts_.begin()) - 1;
    int c = 1;
    for (size_t i = starts_[l]; i < offset; ++i)
        if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) ++c;
    *line = static_cast<int>(l) + 1;
    *col = c;
}

PositionIndex::PositionIndex(const std::string& text, const std::string& file,
                             const LineMap& lines) {
    Scanner scanner(text, file, lines);
    scanner.run();
    index_ = std::move(scanner.index);
}

PositionIndex::Pos PositionIndex::find(const std::string& path) const {
    auto it = index_.find(path);
    return it == index_.end() ? Pos{} : it->second;
}

}  // namespace candela::io
