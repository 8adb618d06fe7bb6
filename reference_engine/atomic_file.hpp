// Output files appear whole or not at all: each is written under a temporary name next to its
// destination (`<name>.<host>-<pid>.partial`) and renamed into place (rename is atomic within a
// file system), so a kill, a full disk or a folder that is not writable never leaves half a file
// where a reader looks.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace gfdr {

// "<host>-<pid>": names this process among the jobs that share a folder.
std::string host_and_process();

// The temporary this process writes `path` under before renaming it into place.
std::filesystem::path temporary_for(const std::filesystem::path& path);

// Throws ConfigError naming `path` if it cannot be written; no temporary stays behind.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

// One file of a set: its name in the folder and a view of its bytes (not copied).
struct OutputFile {
    std::string name;
    std::string_view bytes;
};

// Writes each file into `directory`, creating it if missing. Every temporary is written before
// the first rename, so a failed write (full disk) leaves the previous files as they were. A
// failed rename (rare: the name is taken by a folder) leaves the files renamed before it in
// place; either way no temporary stays behind and the ConfigError names the file.
void write_files_atomically(const std::filesystem::path& directory,
                            std::span<const OutputFile> files);

} // namespace gfdr
