// Output files appear whole or not at all: after a failed write or rename the previous files
// are as they were (or, for a failed rename, as far as the renames got) and no temporary stays.
#include "reference_engine/atomic_file.hpp"
#include "reference_engine/errors.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace gfdr {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test, removed afterwards.
class AtomicFile : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("gfdr_atomic_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    static std::string read(const fs::path& path) {
        std::ifstream in(path, std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        return text.str();
    }
    static void write(const fs::path& path, const std::string& text) {
        std::ofstream(path, std::ios::binary) << text;
    }
    // Every name in the folder that ends in ".partial".
    std::vector<std::string> temporaries() const {
        std::vector<std::string> found;
        for (const auto& entry : fs::recursive_directory_iterator(dir_))
            if (entry.path().extension() == ".partial")
                found.push_back(entry.path().filename().string());
        return found;
    }
    // The message of the ConfigError that `write` throws ("" if none).
    template <class Write>
    static std::string error_of(Write write) {
        try {
            write();
        } catch (const ConfigError& error) {
            return error.what();
        }
        return "";
    }

    fs::path
        dir_; // NOLINT(misc-non-private-member-variables-in-classes): the fixture's tests use it
};

TEST_F(AtomicFile, WritesTheExactBytesAndLeavesNoTemporary) {
    const std::string binary("a\0b\n\xff", 5);
    write_file_atomically(dir_ / "one.bin", binary);
    const std::string first = "first", second = "second";
    const OutputFile files[] = {{"a.txt", first}, {"b.txt", second}};
    write_files_atomically(dir_ / "new" / "folder", files);
    EXPECT_EQ(read(dir_ / "one.bin"), binary);
    EXPECT_EQ(read(dir_ / "new" / "folder" / "a.txt"), "first");
    EXPECT_EQ(read(dir_ / "new" / "folder" / "b.txt"), "second");
    EXPECT_TRUE(temporaries().empty());
}

TEST_F(AtomicFile, AFailedWriteLeavesThePreviousFilesAsTheyWere) {
    write(dir_ / "a.txt", "old");
    // b's temporary cannot be opened: its name is taken by a folder that is not empty.
    fs::create_directories(temporary_for(dir_ / "b.txt") / "inside");
    const std::string a = "new a", b = "new b";
    const OutputFile files[] = {{"a.txt", a}, {"b.txt", b}};
    const std::string message = error_of([&] { write_files_atomically(dir_, files); });
    EXPECT_NE(message.find("b.txt: cannot write"), std::string::npos) << message;
    EXPECT_EQ(read(dir_ / "a.txt"), "old");
    EXPECT_FALSE(fs::exists(temporary_for(dir_ / "a.txt")));
    EXPECT_FALSE(fs::exists(dir_ / "b.txt"));
}

TEST_F(AtomicFile, AFailedRenameLeavesNoTemporary) {
    // b's destination is a folder that is not empty: its rename fails, after a's succeeded.
    fs::create_directories(dir_ / "b.txt" / "inside");
    const std::string a = "new a", b = "new b", c = "new c";
    const OutputFile files[] = {{"a.txt", a}, {"b.txt", b}, {"c.txt", c}};
    const std::string message = error_of([&] { write_files_atomically(dir_, files); });
    EXPECT_NE(message.find("b.txt: cannot rename into place"), std::string::npos) << message;
    EXPECT_TRUE(temporaries().empty());
    EXPECT_FALSE(fs::exists(dir_ / "c.txt"));
}

TEST_F(AtomicFile, TheTemporaryNamesTheHostAndProcess) {
    // Two processes writing one file of a shared folder never share a temporary.
    const std::string name = temporary_for(dir_ / "a.txt").filename().string();
    // (appended, not "-" + to_string: GCC 12 at -O3 warns falsely on that, -Wrestrict)
    const std::string pid = std::string("-").append(std::to_string(::getpid())).append(".partial");
    EXPECT_TRUE(name.starts_with("a.txt.")) << name;
    EXPECT_TRUE(name.ends_with(pid)) << name;
    std::array<char, 256> host{};
    ASSERT_EQ(::gethostname(host.data(), host.size() - 1), 0);
    EXPECT_NE(name.find(host.data()), std::string::npos) << name;
}

TEST_F(AtomicFile, AFolderThatIsAFileIsNamedAndNothingIsWritten) {
    write(dir_ / "taken", "a file");
    const std::string a = "a";
    const OutputFile files[] = {{"a.txt", a}};
    const std::string message = error_of([&] { write_files_atomically(dir_ / "taken", files); });
    EXPECT_NE(message.find("cannot create the output folder"), std::string::npos) << message;
    EXPECT_EQ(read(dir_ / "taken"), "a file");
    const std::string missing =
        error_of([&] { write_file_atomically(dir_ / "no" / "such" / "x.txt", "x"); });
    EXPECT_NE(missing.find("x.txt: cannot write"), std::string::npos) << missing;
    EXPECT_FALSE(fs::exists(dir_ / "no"));
}

} // namespace
} // namespace gfdr
