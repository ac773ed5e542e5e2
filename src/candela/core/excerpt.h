// Quoting input in messages: a hostile value (a 200 MB string, a key of a million characters)
// is never echoed in full.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace candela {

// `text` unchanged when it is at most `max_chars` bytes long; otherwise its first bytes (cut at a
// UTF-8 character boundary) followed by "... (N bytes)", about `max_chars` in all.
std::string excerpt(std::string_view text, size_t max_chars = 80);

}  // namespace candela
