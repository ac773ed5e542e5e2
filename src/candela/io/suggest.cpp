// Did-you-mean suggestions: edit distance to each option and to each synonym of an option.

#include "candela/io/suggest.h"

#include <algorithm>
#include <map>

namespace candela::io {

namespace {

// Words users reach for from other formats, mapped to this format's key (for suggestions only).
const std::map<std::string, std::string>& synonyms() {
    static const std::map<std::string, std::string> kSynonyms = {
        {"ambient", "ka"},         {"diffuse", "kd"},    {"specular", "ks"},
        {"emission", "ke"},        {"emissive", "ke"},   {"reflection", "kr"},
        {"transmission", "kt"},    {"opacity", "alpha"}, {"texture", "diffuse_texture"},
        {"exponent", "shininess"}, {"fovy", "fov"},      {"target", "look_at"},
        {"lookat", "look_at"},     {"eye", "position"},  {"from", "position"},
        {"to", "look_at"},         {"samples", "spp"},   {"resolution", "width"}};
    return kSynonyms;
}

}  // namespace

size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
        }
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& options) {
    // Nothing is near a word longer than every option by more than the limit below, and the
    // edit distance of a hostile 200 MB key would take minutes.
    size_t longest = 0;
    for (const std::string& o : options) longest = std::max(longest, o.size());
    for (const auto& [alias, key] : synonyms()) longest = std::max(longest, alias.size());
    if (word.size() > longest + 3) return "";
    std::string best, via;
    size_t best_d = std::string::npos;
    for (const std::string& o : options) {
        size_t d = edit_distance(word, o);
        if (d < best_d) {
            best_d = d;
            best = o;
            via.clear();
        }
    }
    // A synonym counts only where its key is an option and it is not an option itself.
    for (const auto& [alias, key] : synonyms()) {
        if (std::find(options.begin(), options.end(), key) == options.end()) continue;
        if (std::find(options.begin(), options.end(), alias) != options.end()) continue;
        size_t d = edit_distance(word, alias);
        if (d < best_d) {
            best_d = d;
            best = key;
            via = alias;
        }
    }
    size_t limit = std::max<size_t>(1, std::min<size_t>(3, word.size() / 2));
    if (best_d > limit) return "";
    if (!via.empty()) return " (did you mean \"" + via + "\"? that is \"" + best + "\" here)";
    return " (did you mean \"" + best + "\"?)";
}

}  // namespace candela::io
