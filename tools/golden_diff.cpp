// golden-diff NEW OLD [--mode statistical|tolerance|exact] [--abs A] [--rel R]
//             [--tolerance COLUMN=ABS,REL]... [--skip COLUMN]... [--partner COLUMN=ERROR]...
//             [--z-false-rate P] [--error-blocks R] [--kurtosis PREFIX=K]... [--edge-nan]
// Compares every .tsv table of the folder (or file) OLD with the same table in NEW, row by row
// and column by column, and names each difference. Modes:
//  exact        the cells must be the same text (bit-identical runs within one build);
//  tolerance    |new - old| <= abs + rel |old| per column (defaults --abs/--rel, or per column);
//  statistical  a column X with a partner X_error ("measured": "error", A_measured: A_error) by
//               z = (new - old)/sqrt(e_new^2 + e_old^2) against a threshold for the stated total
//               false-failure rate over all such cells (Bonferroni); with --error-blocks R the
//               partner X_error itself is compared as an estimate of a standard error from R
//               independent blocks (relative sampling error 1/sqrt(2(R-1)), on log(e_new/e_old));
//               --kurtosis PREFIX=K: the block values behind error columns whose name starts
//               with PREFIX have kurtosis K (3 is Gaussian, the default; a spectrum averaged
//               over M segments per block is Gamma-distributed, K = 3 + 6/M): the log of their
//               error estimate then spreads by sqrt((K-1)/(4(R-1))) instead of 1/sqrt(2(R-1));
//               without it, and for every other column, as tolerance. So a run whose trajectory
//               differs (another compiler, CPU or seed) passes where its statistics agree.
//               In a checks table (columns power and passed) a power row, the check that a
//               deliberately wrong input fails, is compared by its `passed` alone: how far the
//               wrong input lands is not a regression target (its z spreads by ~|z|/sqrt(2R)).
//               --edge-nan: tables on a data-dependent grid (omega c/g), whose first and last
//               rows hold data only for some runs, may have NaN on either side in those rows.
// Exit: 0 same, 1 differences, 2 usage or unreadable input.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace {

struct Table {
    std::vector<std::string> columns;
    std::vector<std::vector<std::string>> cells;
};

std::vector<std::string> split_tabs(const std::string& line) {
    std::vector<std::string> out;
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, '\t');) out.push_back(cell);
    return out;
}

Table read_table(const fs::path& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path.string() + ": cannot read");
    Table table;
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        if (table.columns.empty())
            table.columns = split_tabs(line);
        else
            table.cells.push_back(split_tabs(line));
    }
    return table;
}

double parse(const std::string& text) {
    try {
        return std::stod(text);
    } catch (...) {
        return std::nan("");
    }
}

// The column holding X's standard error: "error" for "measured", A_error for A_measured (the
// verify tables' convention), else X_error.
std::map<std::string, std::string> partner_override; // --partner COLUMN=ERROR

std::string error_partner(const std::string& column) {
    if (const auto it = partner_override.find(column); it != partner_override.end())
        return it->second;
    if (column == "measured") return "error";
    const std::string suffix = "_measured";
    if (column.size() > suffix.size() && column.ends_with(suffix))
        return column.substr(0, column.size() - suffix.size()) + "_error";
    return column + "_error";
}

double inverse_normal_tail(double p) { // z with P(Z > z) = p, by bisection on erfc
    double low = 0.0, high = 40.0;
    for (int k = 0; k < 200; ++k) {
        const double mid = 0.5 * (low + high);
        (0.5 * std::erfc(mid / std::sqrt(2.0)) > p ? low : high) = mid;
    }
    return 0.5 * (low + high);
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"Compare verify/simulate/analyze tables with golden data"};
    std::string new_path, old_path, mode = "statistical";
    double abs_tolerance = 0.0, rel_tolerance = 1e-9, false_rate = 1e-3;
    int error_blocks = 0;
    bool edge_nan = false;
    std::vector<std::string> tolerances, skips, partners, kurtoses;
    app.add_option("new", new_path, "new output folder or .tsv")->required();
    app.add_option("old", old_path, "golden folder or .tsv")->required();
    app.add_option("--mode", mode, "statistical (default), tolerance or exact")
        ->check(CLI::IsMember({"statistical", "tolerance", "exact"}));
    app.add_option("--abs", abs_tolerance, "default absolute tolerance");
    app.add_option("--rel", rel_tolerance, "default relative tolerance");
    app.add_option("--tolerance", tolerances, "COLUMN=ABS,REL for one column");
    app.add_option("--skip", skips, "a column not to compare (derived quantities such as z)");
    app.add_option("--partner", partners,
                   "COLUMN=ERROR: ERROR holds COLUMN's standard error (when not COLUMN_error)");
    app.add_option("--z-false-rate", false_rate, "statistical mode: total false-failure rate");
    app.add_flag("--edge-nan", edge_nan,
                 "the first and last rows may be NaN on one side (a data-dependent grid's ends)");
    app.add_option("--error-blocks", error_blocks,
                   "statistical mode: the errors come from at least R independent blocks "
                   "(compare X_error columns statistically; 0: by tolerance)")
        ->check(CLI::Range(0, 1 << 30));
    app.add_option("--kurtosis", kurtoses,
                   "PREFIX=K: error columns starting with PREFIX come from block values of "
                   "kurtosis K (default 3, Gaussian)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& help) {
        return app.exit(help);
    } catch (const CLI::ParseError& error) {
        std::fprintf(stderr, "golden-diff: %s (see --help)\n", error.what());
        return 2;
    }
    std::map<std::string, std::pair<double, double>> per_column;
    for (const auto& t : tolerances) {
        const auto eq = t.find('='), comma = t.find(',');
        if (eq == std::string::npos || comma == std::string::npos || comma < eq) {
            std::fprintf(stderr, "golden-diff: --tolerance %s: expected COLUMN=ABS,REL\n",
                         t.c_str());
            return 2;
        }
        per_column[t.substr(0, eq)] = {std::stod(t.substr(eq + 1, comma - eq - 1)),
                                       std::stod(t.substr(comma + 1))};
    }
    for (const auto& p : partners) {
        const auto eq = p.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == p.size()) {
            std::fprintf(stderr, "golden-diff: --partner %s: expected COLUMN=ERROR_COLUMN\n",
                         p.c_str());
            return 2;
        }
        partner_override[p.substr(0, eq)] = p.substr(eq + 1);
    }
    std::vector<std::pair<std::string, double>> kurtosis_by_prefix;
    for (const auto& k : kurtoses) {
        const auto eq = k.find('=');
        double value = 0.0;
        try {
            if (eq != std::string::npos && eq > 0) value = std::stod(k.substr(eq + 1));
        } catch (const std::exception&) {
        }
        if (!(value >= 1.0)) {
            std::fprintf(stderr,
                         "golden-diff: --kurtosis %s: expected PREFIX=K with K in [1, inf)\n",
                         k.c_str());
            return 2;
        }
        kurtosis_by_prefix.push_back({k.substr(0, eq), value});
    }
    auto kurtosis_of = [&](const std::string& error_column) {
        for (const auto& [prefix, value] : kurtosis_by_prefix)
            if (error_column.compare(0, prefix.size(), prefix) == 0) return value;
        return 3.0;
    };
    const std::set<std::string> skipped(skips.begin(), skips.end());
    std::vector<std::pair<fs::path, fs::path>> pairs;
    if (fs::is_directory(old_path)) {
        for (const auto& entry : fs::directory_iterator(old_path))
            if (entry.path().extension() == ".tsv")
                pairs.push_back({fs::path(new_path) / entry.path().filename(), entry.path()});
        std::sort(pairs.begin(), pairs.end());
    } else {
        pairs.push_back({new_path, old_path});
    }
    if (pairs.empty()) {
        std::fprintf(stderr, "golden-diff: %s: no .tsv tables to compare\n", old_path.c_str());
        return 2;
    }
    try {
        // First pass: count the statistically compared cells (for the Bonferroni threshold).
        std::vector<std::pair<Table, Table>> tables;
        std::size_t statistical_cells = 0;
        for (const auto& [n, o] : pairs) {
            tables.push_back({read_table(n), read_table(o)});
            const Table& old_table = tables.back().second;
            for (const auto& column : old_table.columns) {
                const std::string partner = error_partner(column);
                if (std::find(old_table.columns.begin(), old_table.columns.end(), partner) !=
                    old_table.columns.end())
                    statistical_cells += old_table.cells.size() * (error_blocks > 1 ? 2 : 1);
            }
        }
        const double z_max =
            inverse_normal_tail(false_rate / (2.0 * std::max<std::size_t>(1, statistical_cells)));
        std::size_t differences = 0, compared = 0, edge_skipped = 0;
        for (std::size_t t = 0; t < tables.size(); ++t) {
            const auto& [fresh, golden] = tables[t];
            const std::string name = pairs[t].second.filename().string();
            if (fresh.columns != golden.columns) {
                std::printf("%s: columns differ\n", name.c_str());
                ++differences;
                continue;
            }
            if (fresh.cells.size() != golden.cells.size()) {
                std::printf("%s: %zu rows, golden has %zu\n", name.c_str(), fresh.cells.size(),
                            golden.cells.size());
                ++differences;
                continue;
            }
            auto column_index = [&](const std::string& c) {
                const auto it = std::find(golden.columns.begin(), golden.columns.end(), c);
                return it == golden.columns.end() ? -1
                                                  : static_cast<int>(it - golden.columns.begin());
            };
            // Columns that are the error partner of another column of this table.
            std::set<std::string> error_partners;
            for (const auto& c : golden.columns) {
                const std::string partner = error_partner(c);
                if (column_index(partner) >= 0) error_partners.insert(partner);
            }
            const int power_column = column_index("power"), passed_column = column_index("passed");
            for (std::size_t r = 0; r < golden.cells.size(); ++r) {
                const bool power_row =
                    power_column >= 0 && passed_column >= 0 &&
                    static_cast<std::size_t>(power_column) < golden.cells[r].size() &&
                    parse(golden.cells[r][power_column]) == 1.0;
                for (std::size_t c = 0; c < golden.columns.size(); ++c) {
                    const std::string& column = golden.columns[c];
                    if (skipped.count(column) || c >= golden.cells[r].size() ||
                        c >= fresh.cells[r].size())
                        continue;
                    if (power_row && static_cast<int>(c) != passed_column &&
                        static_cast<int>(c) != power_column)
                        continue;
                    const std::string &a = fresh.cells[r][c], &b = golden.cells[r][c];
                    const double x = parse(a), y = parse(b);
                    const bool edge = r == 0 || r + 1 == golden.cells.size();
                    if (edge_nan && edge && (std::isnan(x) || std::isnan(y))) {
                        ++edge_skipped;
                        continue;
                    }
                    ++compared;
                    bool same = true;
                    std::string detail;
                    const int error_column = column_index(error_partner(column));
                    if (mode == "exact" || (std::isnan(x) && std::isnan(y) && a == b)) {
                        same = a == b;
                    } else if (mode == "statistical" && error_blocks > 1 &&
                               error_partners.count(column)) {
                        // log of a standard-error estimate from R blocks of kurtosis K: sd
                        // sqrt((K-1)/(4(R-1))), 1/sqrt(2(R-1)) for Gaussian blocks; two such.
                        const double sd = std::sqrt(2.0 * (kurtosis_of(column) - 1.0) /
                                                    (4.0 * (error_blocks - 1)));
                        const double z =
                            (x > 0.0 && y > 0.0)
                                ? std::log(x / y) / sd
                                : (x == y ? 0.0 : std::numeric_limits<double>::infinity());
                        same = x == y || std::fabs(z) <= z_max || (std::isnan(x) && std::isnan(y));
                        detail = "error estimates, log ratio z = " + std::to_string(z) +
                                 ", threshold " + std::to_string(z_max);
                    } else if (mode == "statistical" && error_column >= 0) {
                        const double ex = parse(fresh.cells[r][error_column]),
                                     ey = parse(golden.cells[r][error_column]);
                        const double z = (x - y) / std::hypot(ex, ey);
                        same = x == y || std::fabs(z) <= z_max || (std::isnan(x) && std::isnan(y));
                        detail =
                            "z = " + std::to_string(z) + ", threshold " + std::to_string(z_max);
                    } else {
                        const auto tol = per_column.count(column)
                                             ? per_column[column]
                                             : std::pair{abs_tolerance, rel_tolerance};
                        same = a == b ||
                               std::fabs(x - y) <= tol.first + tol.second * std::fabs(y) ||
                               (std::isnan(x) && std::isnan(y));
                        detail = "tolerance " + std::to_string(tol.first) + " + " +
                                 std::to_string(tol.second) + " |old|";
                    }
                    if (!same) {
                        ++differences;
                        std::printf("%s row %zu column %s: new %s, golden %s (%s)\n", name.c_str(),
                                    r + 1, column.c_str(), a.c_str(), b.c_str(),
                                    detail.empty() ? "exact" : detail.c_str());
                    }
                }
            }
        }
        std::printf("golden-diff: %zu tables, %zu cells compared (%s mode), %zu differences",
                    tables.size(), compared, mode.c_str(), differences);
        if (edge_nan) std::printf(", %zu NaN end-row cells skipped (--edge-nan)", edge_skipped);
        std::printf("\n");
        return differences == 0 ? 0 : 1;
    } catch (const std::exception& error) {
        std::fprintf(stderr, "golden-diff: %s\n", error.what());
        return 2;
    }
}
