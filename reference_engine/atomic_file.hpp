// Output files appear whole or not at all: each is written under a temporary name next to its
// destination and renamed into place (rename is atomic within a file system), so a kill, a full
// disk or a folder that is not writable never leaves half a file where a reader looks.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gfdr {

// Throws ConfigError naming `path` if it cannot be written; no temporary stays behind.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

// Writes each (file name, bytes) into `directory`, creating it if missing: every temporary is
// written before the first rename, so a failed write leaves the previous files as they were.
void write_files_atomically(const std::filesystem::path& directory,
                            const std::vector<std::pair<std::string, std::string>>& files);

} // namespace gfdr
