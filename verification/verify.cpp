// verify --list | --case NAME [--scale quick|full] [--seed S] [--threads N] [--out DIR]
// Exit: 0 the case passes (every check, power checks failing as they should), 1 it fails,
// 2 bad usage, 3 internal error.
#include "cases.hpp"
#include "reference_engine/atomic_file.hpp"
#include "reference_engine/errors.hpp"
#include "reference_engine/run_info.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using namespace gfdr::verify;

namespace {

std::string number(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.10g", value);
    return buffer;
}

std::string table_text(const Table& table) {
    std::string text = "# " + table.comment + "\n";
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
        if (c) text += '\t';
        text += table.columns[c];
    }
    text += "\n";
    for (const auto& row : table.rows) {
        for (std::size_t c = 0; c < row.size(); ++c) {
            if (c) text += '\t';
            text += number(row[c]);
        }
        text += "\n";
    }
    return text;
}

const char* verdict(const Check& c) {
    if (!c.finite()) return "FAIL (not finite)"; // power or not
    if (c.power) return c.passed() ? "PASS (fails as it must)" : "FAIL (no power)";
    return c.passed() ? "PASS" : "FAIL";
}

// measured +- error (+- systematic), to three significant digits of the error (the files keep
// every digit).
std::string measured_text(const Check& c) {
    if (!(c.error > 0.0) || !std::isfinite(c.error))
        return number(c.measured) + " +- " + number(c.error);
    const int decimals = std::max(0, 2 - static_cast<int>(std::floor(std::log10(c.error))));
    char buffer[96];
    if (c.systematic > 0.0)
        std::snprintf(buffer, sizeof buffer, "%.*f +- %.*f +- %.*f sys", decimals, c.measured,
                      decimals, c.error, decimals, c.systematic);
    else
        std::snprintf(buffer, sizeof buffer, "%.*f +- %.*f", decimals, c.measured, decimals,
                      c.error);
    return buffer;
}

void print_table(const CaseResult& result) {
    std::printf("%-62s %30s %12s %9s %7s  %s\n", "quantity", "measured +- error", "expected", "z",
                "|z|max", "result");
    for (const Check& c : result.checks)
        std::printf("%-62s %30s %12s %9.3f %7.3f  %s\n", c.quantity.c_str(),
                    measured_text(c).c_str(), number(c.expected).c_str(), c.z(), c.threshold,
                    verdict(c));
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"Analytic verification cases of granular-fdr"};
    bool list = false, quiet = false, update = false;
    std::string name, scale = "quick", out_dir;
    std::uint64_t seed = 1;
    int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    app.add_flag("--list", list, "list the cases");
    app.add_option("--case", name, "case to run");
    app.add_option("--scale", scale, "quick (default) or full")
        ->check(CLI::IsMember({"quick", "full"}));
    app.add_option("--seed", seed, "base seed (fixed by default, so results are deterministic)");
    app.add_option("--threads", threads, "threads (results do not depend on it)")
        ->check(CLI::Range(1, 1024));
    app.add_option("--out", out_dir, "output folder (default verify_output/CASE)");
    app.add_flag("--quiet", quiet, "no progress on stderr");
    app.set_version_flag("--version", gfdr::version_string(),
                         "the version every output of this build carries");
    app.add_flag("--update", update,
                 "write the outputs to golden_data/CASE (quick scale, default seed)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& help) {
        return app.exit(help);
    } catch (const CLI::CallForVersion& version) {
        return app.exit(version);
    } catch (const CLI::ParseError& error) {
        std::fprintf(stderr, "verify: %s (see --help)\n", error.what());
        return 2;
    }
    if (list) {
        for (const CaseInfo& c : all_cases())
            std::printf("%-22s %s\n", c.name.c_str(), c.claim.c_str());
        return 0;
    }
    const CaseInfo* chosen = nullptr;
    for (const CaseInfo& c : all_cases())
        if (c.name == name) chosen = &c;
    if (!chosen) {
        std::string names;
        for (const CaseInfo& c : all_cases()) {
            if (!names.empty()) names += ", ";
            names += c.name;
        }
        std::fprintf(stderr, "verify: --case %s: unknown case (valid: %s)\n",
                     name.empty() ? "(missing)" : name.c_str(), names.c_str());
        return 2;
    }
    CaseOptions options;
    options.scale = scale == "full" ? Scale::full : Scale::quick;
    options.seed = seed;
    options.threads = threads;
    options.quiet = quiet;
    if (options.scale == Scale::full)
        std::fprintf(stderr, "[verify] %s at full scale: %s\n", chosen->name.c_str(),
                     chosen->full_cost.c_str());
    fs::path dir = out_dir.empty() ? fs::path("verify_output") / chosen->name : fs::path(out_dir);
    if (update) {
        if (options.scale != Scale::quick || seed != 1) {
            std::fprintf(stderr,
                         "verify: --update: golden data are quick scale with the default seed 1\n");
            return 2;
        }
        dir = fs::path(GFDR_SOURCE_DIR) / "golden_data" / chosen->name;
    }
    try {
        const auto start = std::chrono::steady_clock::now();
        const CaseResult result = chosen->run(options);
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const bool passed = all_passed(result);
        std::printf("verify --case %s --scale %s --seed %llu\n", chosen->name.c_str(),
                    scale.c_str(), static_cast<unsigned long long>(seed));
        print_table(result);
        for (const auto& note : result.notes) std::printf("note: %s\n", note.c_str());
        std::printf("%s: %s (%.1f s, %.3g events)\n", chosen->name.c_str(),
                    passed ? "PASSED" : "FAILED", wall, result.events);

        nlohmann::json summary;
        summary["case"] = chosen->name;
        summary["claim"] = chosen->claim;
        summary["scale"] = scale;
        summary["seed"] = seed;
        summary["threads"] = threads;
        summary["version"] = gfdr::version_string();
        summary["compiler"] = gfdr::compiler_string();
        summary["flags"] = gfdr::compile_flags();
        summary["command"] = "verify --case " + chosen->name + " --scale " + scale + " --seed " +
                             std::to_string(seed);
        summary["wall_time_s"] = wall;
        summary["events"] = result.events;
        summary["passed"] = passed;
        summary["notes"] = result.notes;
        Table checks{
            "checks",
            {"measured", "error", "expected", "systematic", "z", "threshold", "power", "passed"},
            {},
            "one row per check, in the order of the checks array of summary.json"};
        for (const Check& c : result.checks) {
            summary["checks"].push_back({{"quantity", c.quantity},
                                         {"measured", c.measured},
                                         {"error", c.error},
                                         {"expected", c.expected},
                                         {"systematic", c.systematic},
                                         {"z", c.z()},
                                         {"threshold", c.threshold},
                                         {"power", c.power},
                                         {"passed", c.passed()},
                                         {"note", c.note}});
            checks.rows.push_back({c.measured, c.error, c.expected, c.systematic, c.z(),
                                   c.threshold, c.power ? 1.0 : 0.0, c.passed() ? 1.0 : 0.0});
        }
        std::vector<std::string> texts{table_text(checks)};
        for (const Table& t : result.tables) texts.push_back(table_text(t));
        texts.push_back(summary.dump(2) + "\n");
        std::vector<gfdr::OutputFile> files{{"checks.tsv", texts.front()}};
        for (std::size_t i = 0; i < result.tables.size(); ++i)
            files.push_back({result.tables[i].name + ".tsv", texts[i + 1]});
        files.push_back({"summary.json", texts.back()});
        gfdr::write_files_atomically(dir, files);
        const std::string plot = "/usr/bin/python3 " + std::string(GFDR_SOURCE_DIR) +
                                 "/verification/plot_case.py '" + dir.string() +
                                 "' >/dev/null 2>&1";
        if (!update && std::system(plot.c_str()) != 0 && !quiet)
            std::fprintf(stderr, "[verify] plot not written (matplotlib missing?)\n");
        return passed ? 0 : 1;
    } catch (const gfdr::ConfigError& error) {
        std::fprintf(stderr, "verify: %s\n", error.what());
        return 2;
    } catch (const std::exception& error) {
        std::fprintf(stderr, "verify: internal error: %s\n", error.what());
        return 3;
    }
}
