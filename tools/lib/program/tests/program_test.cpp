#include "program/program.hpp"

#include "reference_engine/errors.hpp"
#include "reference_engine/run_info.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>

namespace gfdr::program {
namespace {

int run_captured(const std::function<int()>& body, std::string& printed) {
    testing::internal::CaptureStderr();
    const int code = run("prog", body);
    printed = testing::internal::GetCapturedStderr();
    return code;
}

TEST(ProgramRun, MapsEachErrorToItsExitCodeAndOneLine) {
    std::string printed;
    EXPECT_EQ(run_captured([] { return 0; }, printed), 0);
    EXPECT_EQ(printed, "");
    EXPECT_EQ(run_captured([] { return 1; }, printed), 1);
    EXPECT_EQ(run_captured([]() -> int { throw ConfigError("scene.toml: system.n = 0"); }, printed),
              2);
    EXPECT_EQ(printed, "prog: scene.toml: system.n = 0\n");
    EXPECT_EQ(run_captured([]() -> int { throw SimulationError("stalled clock"); }, printed), 3);
    EXPECT_EQ(printed, "prog: stalled clock\n");
    EXPECT_EQ(run_captured([]() -> int { throw std::logic_error("bug"); }, printed), 3);
    EXPECT_EQ(printed, "prog: internal error: bug\n");
}

std::optional<int> parse_words(std::vector<std::string> words, std::string& out, std::string& err) {
    CLI::App app{"test"};
    int value = 0;
    app.add_option("--value", value)->check(CLI::Range(1, 9));
    add_version_flag(app);
    std::vector<char*> argv;
    argv.reserve(words.size());
    for (std::string& w : words) argv.push_back(w.data());
    testing::internal::CaptureStdout();
    testing::internal::CaptureStderr();
    const auto code = parse(app, static_cast<int>(argv.size()), argv.data(), "prog");
    out = testing::internal::GetCapturedStdout();
    err = testing::internal::GetCapturedStderr();
    return code;
}

TEST(ProgramParse, VersionHelpAndBadInput) {
    std::string out, err;
    EXPECT_EQ(parse_words({"prog", "--value", "3"}, out, err), std::nullopt);
    EXPECT_EQ(parse_words({"prog", "--version"}, out, err), 0);
    EXPECT_EQ(out, version_string() + "\n");
    EXPECT_EQ(parse_words({"prog", "--help"}, out, err), 0);
    EXPECT_NE(out.find("--version"), std::string::npos);
    EXPECT_EQ(parse_words({"prog", "--value", "12"}, out, err), 2);
    EXPECT_EQ(err.rfind("prog: --value: ", 0), 0u) << err;
    EXPECT_NE(err.find("(see --help)\n"), std::string::npos);
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1);
}

TEST(ProgramFolder, HoldsTheRunningExecutableAndItsScripts) {
    const std::filesystem::path here = folder();
    EXPECT_TRUE(std::filesystem::exists(here / "program_test"));
    const std::filesystem::path script = here / "program_test_script.py";
    std::ofstream(script)
        << "import sys\nsys.exit(0 if sys.argv[1:] == [\"a b\", \"it's\"] else 5)\n";
    EXPECT_EQ(run_script("program_test_script.py", {"a b", "it's"}, true), 0);
    EXPECT_NE(run_script("program_test_script.py", {"a", "b"}, true), 0);
    EXPECT_NE(run_script("no_such_script.py", {}, true), 0);
    std::filesystem::remove(script);
}

} // namespace
} // namespace gfdr::program
