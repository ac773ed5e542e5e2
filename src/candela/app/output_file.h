// The command line's output files: checked before the work starts, written atomically after.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace candela::app {

// Makes `path` ready to be written before any work is done: its folder is created (with its
// parents) when missing; a path that is a folder, or that exists but is not a regular file, is
// refused, and so is a read-only file (no write permission bit, or not writable by this user)
// unless `force`. `what` names the file in messages ("image", "checkpoint"). Throws
// candela::Error with the real cause.
void prepare_output(const std::filesystem::path& path, bool force, const std::string& what);

// Writes `path` by calling write(tmp) for a file beside it (`path` + ".partial" + its extension),
// then renaming that over `path`, so that an existing file is replaced only by a complete one.
// An existing file's mode is kept, and its owner and group where this process may set them (a
// warning says when it may not). On failure the partial file is removed and candela::Error names
// the cause (the rename's error, not a later one's).
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(const std::string& tmp)>& write);

// The whole file, or candela::Error naming it and the cause.
std::vector<uint8_t> read_bytes(const std::filesystem::path& path);
// Writes `bytes` to `path` (not atomically: give it write_atomically's tmp).
void write_bytes(const std::string& path, const std::vector<uint8_t>& bytes);

}  // namespace candela::app
