// Did-you-mean suggestions for misspelt keys and names: the Levenshtein edit distance and the
// nearest of a set of options, counting words users bring from other formats ("diffuse" → kd).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace candela::io {

// The Levenshtein edit distance (declared in scene_json.h too, its public home).
size_t edit_distance(const std::string& a, const std::string& b);

// " (did you mean \"x\"?)" for the option nearest `word`, or, where a synonym from another
// format is nearer, " (did you mean \"via\"? that is \"x\" here)"; "" when nothing is near
// (more than max(1, min(3, |word| / 2)) edits away). Ready to append to a message.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& options);

}  // namespace candela::io
