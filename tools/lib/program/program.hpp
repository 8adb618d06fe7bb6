// What every program shares: --version, the command line's errors, the mapping of exceptions to
// exit codes (0 ok, 2 bad input, 3 simulation or internal error), and the folder of its own
// executable, where the build copies the program's plotting script.
#pragma once

#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace gfdr::program {

// --version prints the version string every output of this build carries.
void add_version_flag(CLI::App& app);

// Parses the command line. Returns the exit code when the program stops here: 0 after --help
// or --version, 2 after one line "NAME: problem (see --help)" on stderr.
std::optional<int> parse(CLI::App& app, int argc, char** argv, const std::string& name);

// Runs the program's body and turns what escapes it into one line on stderr and an exit code:
// ConfigError "NAME: message" 2, SimulationError "NAME: message" 3, anything else
// "NAME: internal error: message" 3.
int run(const std::string& name, const std::function<int()>& body);

// The folder holding the running executable.
std::filesystem::path folder();

// /usr/bin/python3 SCRIPT ARGS... for a script beside the executable, with its output kept or
// discarded; returns the command's exit status (non-zero when it could not run).
int run_script(const std::string& script, const std::vector<std::string>& args,
               bool discard_output);

} // namespace gfdr::program
