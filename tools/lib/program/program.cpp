#include "program/program.hpp"

#include "reference_engine/errors.hpp"
#include "reference_engine/run_info.hpp"

#include <cstdio>
#include <cstdlib>
#include <exception>

namespace gfdr::program {

void add_version_flag(CLI::App& app) {
    app.set_version_flag("--version", version_string(),
                         "the version every output of this build carries");
}

std::optional<int> parse(CLI::App& app, int argc, char** argv, const std::string& name) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& help) {
        return app.exit(help);
    } catch (const CLI::CallForAllHelp& help) {
        return app.exit(help);
    } catch (const CLI::CallForVersion& version) {
        return app.exit(version);
    } catch (const CLI::ParseError& error) {
        std::fprintf(stderr, "%s: %s (see --help)\n", name.c_str(), error.what());
        return 2;
    }
    return std::nullopt;
}

int run(const std::string& name, const std::function<int()>& body) {
    try {
        return body();
    } catch (const ConfigError& error) {
        std::fprintf(stderr, "%s: %s\n", name.c_str(), error.what());
        return 2;
    } catch (const SimulationError& error) {
        std::fprintf(stderr, "%s: %s\n", name.c_str(), error.what());
        return 3;
    } catch (const std::exception& error) {
        std::fprintf(stderr, "%s: internal error: %s\n", name.c_str(), error.what());
        return 3;
    }
}

std::filesystem::path folder() {
    // Linux names the running executable here; the build puts a program's scripts beside it.
    return std::filesystem::read_symlink("/proc/self/exe").parent_path();
}

namespace {

// Single quotes for the shell, each embedded quote closed, escaped and reopened.
std::string quoted(const std::string& text) {
    std::string out = "'";
    for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

} // namespace

int run_script(const std::string& script, const std::vector<std::string>& args,
               bool discard_output) {
    std::string command = "/usr/bin/python3 " + quoted((folder() / script).string());
    for (const std::string& arg : args) command += " " + quoted(arg);
    if (discard_output) command += " >/dev/null 2>&1";
    // NOLINTNEXTLINE(concurrency-mt-unsafe): programs run scripts after their worker threads end
    return std::system(command.c_str());
}

} // namespace gfdr::program
