// Writes a set of files into a directory so that a failure leaves no half-written output:
// everything is first written to hidden temporaries next to its destination and only renamed
// into place once every file has been written (rename is atomic within a file system).
// Temporaries are removed if commit() is never reached.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace gfdr::analysis {

class StagedOutput {
  public:
    explicit StagedOutput(std::filesystem::path directory);
    ~StagedOutput();
    StagedOutput(const StagedOutput&) = delete;
    StagedOutput& operator=(const StagedOutput&) = delete;

    void add(std::string file_name, std::string content);
    // Creates the directory if needed, writes all temporaries, then renames them. Throws
    // std::runtime_error (after removing what it wrote) if any step fails.
    void commit();
    const std::filesystem::path& directory() const { return directory_; }

  private:
    std::filesystem::path directory_;
    std::vector<std::pair<std::string, std::string>> files_;
    std::vector<std::filesystem::path> temporaries_;
    bool created_directory_ = false;
    bool committed_ = false;
};

} // namespace gfdr::analysis
