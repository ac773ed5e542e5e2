// Input files as the loaders open them. A path that exists but is not a regular file — a folder,
// /dev/zero, a FIFO — is refused by name: it is neither read (a device never ends) nor reported
// as missing.
#pragma once

#include <string>
#include <vector>

namespace candela::io {

// "" when `path` names a regular file (symbolic links followed); otherwise what is wrong with it,
// ready to follow the file's name in a message: "not found", "is not a regular file (a
// directory)", "is not a regular file (a character device)", ... Never throws.
std::string file_problem(const std::string& path);

// The whole of a regular file. Throws candela::Error naming `path`: "<what> not found",
// "<what> is not a regular file (...)" or "cannot read <what>".
std::vector<unsigned char> read_file_bytes(const std::string& path, const std::string& what);
// The same, as text.
std::string read_file_text(const std::string& path, const std::string& what);

}  // namespace candela::io
