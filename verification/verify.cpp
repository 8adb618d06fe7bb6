// verify --list | --case NAME [--scale quick|full] [--seed S] [--threads N] [--out DIR]
// Exit: 0 the case passes (every check, power checks failing as they should), 1 it fails,
// 2 bad usage, 3 internal error. --update writes the outputs to golden_data/NAME of the current
// folder (the repository root).
#include "program/program.hpp"
#include "reference_engine/atomic_file.hpp"
#include "reference_engine/errors.hpp"
#include "reference_engine/run_info.hpp"
#include "verification/cases.hpp"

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

const CaseInfo& find_case(const std::string& name) {
    std::string names;
    for (const CaseInfo& c : all_cases()) {
        if (c.name == name) return c;
        names += (names.empty() ? "" : ", ") + c.name;
    }
    throw gfdr::ConfigError("--case " + (name.empty() ? std::string("(missing)") : name) +
                            ": unknown case (valid: " + names + ")");
}

nlohmann::json summary_json(const CaseInfo& info, const CaseOptions& options,
                            const CaseResult& result, double wall) {
    const std::string scale = options.scale == Scale::full ? "full" : "quick";
    nlohmann::json summary;
    summary["case"] = info.name;
    summary["claim"] = info.claim;
    summary["scale"] = scale;
    summary["seed"] = options.seed;
    summary["threads"] = options.threads;
    summary["version"] = gfdr::version_string();
    summary["compiler"] = gfdr::compiler_string();
    summary["flags"] = gfdr::compile_flags();
    summary["command"] = "verify --case " + info.name + " --scale " + scale + " --seed " +
                         std::to_string(options.seed);
    summary["wall_time_s"] = wall;
    summary["events"] = result.events;
    summary["passed"] = all_passed(result);
    summary["notes"] = result.notes;
    for (const Check& c : result.checks)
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
    return summary;
}

Table checks_table(const CaseResult& result) {
    Table checks{
        "checks",
        {"measured", "error", "expected", "systematic", "z", "threshold", "power", "passed"},
        {},
        "one row per check, in the order of the checks array of summary.json"};
    for (const Check& c : result.checks)
        checks.rows.push_back({c.measured, c.error, c.expected, c.systematic, c.z(), c.threshold,
                               c.power ? 1.0 : 0.0, c.passed() ? 1.0 : 0.0});
    return checks;
}

// checks.tsv, the case's tables and summary.json, all or nothing.
void write_outputs(const fs::path& dir, const nlohmann::json& summary, const CaseResult& result) {
    // OutputFile views its bytes: the texts live here until the files are written.
    std::vector<std::pair<std::string, std::string>> texts{
        {"checks.tsv", table_text(checks_table(result))}};
    for (const Table& t : result.tables) texts.emplace_back(t.name + ".tsv", table_text(t));
    texts.emplace_back("summary.json", summary.dump(2) + "\n");
    std::vector<gfdr::OutputFile> files;
    files.reserve(texts.size());
    for (const auto& [name, text] : texts) files.push_back({name, text});
    gfdr::write_files_atomically(dir, files);
}

int run_case(const CaseInfo& info, const CaseOptions& options, const fs::path& dir, bool plot) {
    const auto start = std::chrono::steady_clock::now();
    const CaseResult result = info.run(options);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const nlohmann::json summary = summary_json(info, options, result, wall);
    const bool passed = summary["passed"].get<bool>();
    std::printf("%s\n", summary["command"].get<std::string>().c_str());
    print_table(result);
    for (const auto& note : result.notes) std::printf("note: %s\n", note.c_str());
    std::printf("%s: %s (%.1f s, %.3g events)\n", info.name.c_str(), passed ? "PASSED" : "FAILED",
                wall, result.events);
    write_outputs(dir, summary, result);
    if (plot && gfdr::program::run_script("plot_case.py", {dir.string()}, true) != 0 &&
        !options.quiet)
        std::fprintf(stderr, "[verify] plot not written (matplotlib missing?)\n");
    return passed ? 0 : 1;
}

// Golden data are the quick-scale outputs at seed 1, written into the repository's golden_data/
// from its root.
fs::path golden_folder(const CaseInfo& info, const CaseOptions& options) {
    if (options.scale != Scale::quick || options.seed != 1)
        throw gfdr::ConfigError("--update: golden data are quick scale with the default seed 1");
    if (!fs::is_directory("golden_data"))
        throw gfdr::ConfigError("--update: no golden_data/ here (run it from the repository root)");
    return fs::path("golden_data") / info.name;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"Analytic verification cases of granular-fdr"};
    bool list = false, update = false;
    std::string name, scale = "quick", out_dir;
    CaseOptions options;
    options.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    app.add_flag("--list", list, "list the cases");
    app.add_option("--case", name, "case to run");
    app.add_option("--scale", scale, "quick (default) or full")
        ->check(CLI::IsMember({"quick", "full"}));
    app.add_option("--seed", options.seed,
                   "base seed (fixed by default, so results are deterministic)");
    app.add_option("--threads", options.threads, "threads (results do not depend on it)")
        ->check(CLI::Range(1, 1024));
    app.add_option("--out", out_dir, "output folder (default verify_output/CASE)");
    app.add_flag("--quiet", options.quiet, "no progress on stderr");
    gfdr::program::add_version_flag(app);
    app.add_flag("--update", update,
                 "write the outputs to golden_data/CASE (quick scale, default seed; from the "
                 "repository root)");
    if (const auto code = gfdr::program::parse(app, argc, argv, "verify")) return *code;
    return gfdr::program::run("verify", [&] {
        if (list) {
            for (const CaseInfo& c : all_cases())
                std::printf("%-22s %s\n", c.name.c_str(), c.claim.c_str());
            return 0;
        }
        const CaseInfo& chosen = find_case(name);
        options.scale = scale == "full" ? Scale::full : Scale::quick;
        const fs::path dir = update            ? golden_folder(chosen, options)
                             : out_dir.empty() ? fs::path("verify_output") / chosen.name
                                               : fs::path(out_dir);
        if (options.scale == Scale::full)
            std::fprintf(stderr, "[verify] %s at full scale: %s\n", chosen.name.c_str(),
                         chosen.full_cost.c_str());
        return run_case(chosen, options, dir, !update);
    });
}
