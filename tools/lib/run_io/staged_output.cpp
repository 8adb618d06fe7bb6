#include "staged_output.hpp"

#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <system_error>

namespace gfdr::analysis {

StagedOutput::StagedOutput(std::filesystem::path directory) : directory_(std::move(directory)) {}

StagedOutput::~StagedOutput() {
    if (committed_) return;
    std::error_code ignored;
    for (const auto& t : temporaries_) std::filesystem::remove(t, ignored);
    if (created_directory_) std::filesystem::remove(directory_, ignored); // only if still empty
}

void StagedOutput::add(std::string file_name, std::string content) {
    files_.emplace_back(std::move(file_name), std::move(content));
}

void StagedOutput::commit() {
    std::error_code ec;
    if (std::filesystem::exists(directory_) && !std::filesystem::is_directory(directory_))
        throw std::runtime_error(directory_.string() + " exists and is not a directory");
    if (!std::filesystem::exists(directory_)) {
        std::filesystem::create_directories(directory_, ec);
        if (ec)
            throw std::runtime_error("cannot create " + directory_.string() + ": " + ec.message());
        created_directory_ = true;
    }
    const std::string suffix = ".tmp-" + std::to_string(::getpid());
    for (const auto& [name, content] : files_) {
        std::string hidden = ".";
        hidden += name;
        hidden += suffix;
        const std::filesystem::path temporary = directory_ / hidden;
        temporaries_.push_back(temporary);
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        out << content;
        out.close();
        if (!out) throw std::runtime_error("cannot write " + temporary.string());
    }
    for (std::size_t i = 0; i < files_.size(); ++i) {
        std::filesystem::rename(temporaries_[i], directory_ / files_[i].first, ec);
        if (ec)
            throw std::runtime_error("cannot rename " + temporaries_[i].string() + ": " +
                                     ec.message());
    }
    committed_ = true;
}

} // namespace gfdr::analysis
