#include "atomic_file.hpp"

#include "errors.hpp"

#include <fstream>
#include <system_error>

namespace gfdr {

namespace {

std::filesystem::path temporary_for(const std::filesystem::path& path) {
    return path.string() + ".partial";
}

void write_temporary(const std::filesystem::path& path, std::string_view bytes) {
    const std::filesystem::path temporary = temporary_for(path);
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close(); // flushes, so a failure of the last write shows in the state checked below
    if (!out) {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        throw ConfigError(path.string() + ": cannot write (disk full or folder not writable)");
    }
}

void rename_into_place(const std::filesystem::path& path) {
    std::error_code error;
    std::filesystem::rename(temporary_for(path), path, error);
    if (error) {
        std::error_code ignored;
        std::filesystem::remove(temporary_for(path), ignored);
        throw ConfigError(path.string() + ": cannot rename into place (" + error.message() + ")");
    }
}

} // namespace

void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
    write_temporary(path, bytes);
    rename_into_place(path);
}

void write_files_atomically(const std::filesystem::path& directory,
                            const std::vector<std::pair<std::string, std::string>>& files) {
    std::error_code error;
    std::filesystem::create_directories(directory, error);
    if (error || !std::filesystem::is_directory(directory))
        throw ConfigError(directory.string() + ": cannot create the output folder (" +
                          error.message() + ")");
    try {
        for (const auto& [name, bytes] : files) write_temporary(directory / name, bytes);
    } catch (const ConfigError&) {
        for (const auto& [name, bytes] : files)
            std::filesystem::remove(temporary_for(directory / name), error);
        throw;
    }
    for (const auto& [name, bytes] : files) rename_into_place(directory / name);
}

} // namespace gfdr
