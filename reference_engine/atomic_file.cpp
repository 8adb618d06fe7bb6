#include "atomic_file.hpp"

#include "errors.hpp"

#include <unistd.h>

#include <array>
#include <fstream>
#include <system_error>

namespace gfdr {

std::string host_and_process() {
    std::array<char, 256> host{};
    if (::gethostname(host.data(), host.size() - 1) != 0) host[0] = '\0';
    return std::string(host.data()).append("-").append(std::to_string(::getpid()));
}

std::filesystem::path temporary_for(const std::filesystem::path& path) {
    // Host and process in the name: jobs on a cluster that write the same file of a shared
    // folder (the same bytes, whoever writes them) must not truncate each other's temporary.
    return path.string() + "." + host_and_process() + ".partial";
}

namespace {

void remove_temporaries(const std::filesystem::path& directory, std::span<const OutputFile> files) {
    std::error_code ignored;
    for (const OutputFile& file : files)
        std::filesystem::remove(temporary_for(directory / file.name), ignored);
}

void write_temporary(const std::filesystem::path& path, std::string_view bytes) {
    std::ofstream out(temporary_for(path), std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close(); // flushes, so a failure of the last write shows in the state checked below
    if (!out)
        throw ConfigError(path.string() + ": cannot write (disk full or folder not writable)");
}

void rename_into_place(const std::filesystem::path& path) {
    std::error_code error;
    std::filesystem::rename(temporary_for(path), path, error);
    if (error)
        throw ConfigError(path.string() + ": cannot rename into place (" + error.message() + ")");
}

} // namespace

void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
    try {
        write_temporary(path, bytes);
        rename_into_place(path);
    } catch (const ConfigError&) {
        std::error_code ignored;
        std::filesystem::remove(temporary_for(path), ignored);
        throw;
    }
}

void write_files_atomically(const std::filesystem::path& directory,
                            std::span<const OutputFile> files) {
    std::error_code error;
    std::filesystem::create_directories(directory, error);
    if (error || !std::filesystem::is_directory(directory))
        throw ConfigError(directory.string() + ": cannot create the output folder (" +
                          error.message() + ")");
    try {
        for (const OutputFile& file : files) write_temporary(directory / file.name, file.bytes);
        for (const OutputFile& file : files) rename_into_place(directory / file.name);
    } catch (const ConfigError&) {
        remove_temporaries(directory, files);
        throw;
    }
}

} // namespace gfdr
