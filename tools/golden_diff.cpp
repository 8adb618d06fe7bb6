// golden-diff NEW OLD [--mode statistical|tolerance|exact] [--abs A] [--rel R]
//             [--tolerance COLUMN=ABS,REL]... [--skip COLUMN]... [--partner COLUMN=ERROR]...
//             [--z-false-rate P] [--error-blocks R] [--kurtosis PREFIX=K]... [--edge-nan]
//             [--rows-per-dof PREFIX=K]... [--chi2-report]
// Compares every .tsv table of the folder (or file) OLD with the same table in NEW, row by row
// and column by column, and names each difference. Modes:
//  exact        the cells must be the same text (bit-identical runs within one build);
//  tolerance    |new - old| <= abs + rel |old| per column (defaults --abs/--rel, or per column);
//  statistical  a column X with a partner X_error ("measured": "error", A_measured: A_error) by
//               z = (new - old)/sqrt(e_new^2 + e_old^2); with --error-blocks R the partner
//               X_error itself is compared as an estimate of a standard error from R
//               independent blocks (relative sampling error 1/sqrt(2(R-1)), on log(e_new/e_old));
//               --kurtosis PREFIX=K: the block values behind error columns whose name starts
//               with PREFIX have kurtosis K (3 is Gaussian, the default; a spectrum averaged
//               over M segments per block is Gamma-distributed, K = 3 + 6/M): the log of their
//               error estimate then spreads by sqrt((K-1)/(4(R-1))) instead of 1/sqrt(2(R-1));
//               without it, and for every other column, as tolerance. So a run whose trajectory
//               differs (another compiler, CPU or seed) passes where its statistics agree.
//               Two tests share the total false-failure rate (--z-false-rate) equally: every
//               cell's |z| against a Bonferroni threshold over all statistical cells, and every
//               statistical column's sum of z^2 against chi^2 with one degree of freedom per
//               row (Bonferroni over the columns), which a coherent shift of a whole profile
//               by a fraction of its errors fails (not in a checks table, whose rows are
//               different quantities). --rows-per-dof PREFIX=K: in columns starting
//               with PREFIX neighbouring rows are correlated over about K rows (a smoothed or
//               cumulative curve): their sum of z^2 is compared as K chi^2 with rows / K
//               degrees of freedom; PREFIX may name its table, TABLE.tsv:PREFIX.
//               In a checks table (columns power and passed) a power row, the check that a
//               deliberately wrong input fails, is compared by its `passed` alone: how far the
//               wrong input lands is not a regression target (its z spreads by ~|z|/sqrt(2R)).
//               So is a score row (error 1, expected 0), whose measured value is itself a z:
//               the worst of n scores or the z of a p, not a normal quantity with error 1 (the
//               signed worst of 44 scores lands near -2.5 or +2.5 from seed to seed).
//               --edge-nan: tables on a data-dependent grid (omega c/g), whose first and last
//               rows hold data only for some runs, may have NaN on either side in those rows.
// When OLD is a folder holding compare.toml, its options come first (the command line adds to
// them): error_blocks = R, edge_nan = true, skip = ["COLUMN", ...], and tables
// partner = {COLUMN = "ERROR"}, kurtosis = {PREFIX = K}, rows_per_dof = {PREFIX = K}.
// Exit: 0 same, 1 differences, 2 usage or unreadable input.
#include "program/program.hpp"
#include "reference_engine/errors.hpp"

#include <gsl/gsl_cdf.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace {

struct Table {
    std::vector<std::string> columns;
    std::vector<std::vector<std::string>> cells;
};

struct Options {
    std::string mode = "statistical";
    double abs_tolerance = 0.0, rel_tolerance = 1e-9, false_rate = 1e-3;
    int error_blocks = 0;
    bool edge_nan = false, chi_square_report = false;
    std::map<std::string, std::pair<double, double>> tolerance_of; // --tolerance
    std::set<std::string> skipped;
    std::map<std::string, std::string> partner_of;               // --partner
    std::vector<std::pair<std::string, double>> kurtosis_prefix; // --kurtosis
    std::vector<std::pair<std::string, double>> rows_per_dof;    // --rows-per-dof
};

std::vector<std::string> split_tabs(const std::string& line) {
    std::vector<std::string> out;
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, '\t');) out.push_back(cell);
    return out;
}

Table read_table(const fs::path& path) {
    std::ifstream in(path);
    if (!in) throw gfdr::ConfigError(path.string() + ": cannot read");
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

// PREFIX=VALUE with VALUE >= minimum, or nullopt.
std::optional<std::pair<std::string, double>> prefix_value(const std::string& text,
                                                           double minimum) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0) return std::nullopt;
    const double value = parse(text.substr(eq + 1));
    if (!(value >= minimum) || std::isinf(value)) return std::nullopt;
    return std::pair{text.substr(0, eq), value};
}

double by_prefix(const std::vector<std::pair<std::string, double>>& table,
                 const std::string& column, double otherwise) {
    for (const auto& [prefix, value] : table)
        if (column.compare(0, prefix.size(), prefix) == 0) return value;
    return otherwise;
}

// The column holding X's standard error: "error" for "measured", A_error for A_measured (the
// verify tables' convention), else X_error.
std::string error_partner(const std::string& column, const Options& options) {
    if (const auto it = options.partner_of.find(column); it != options.partner_of.end())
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

// How one table compares its columns: the index of each, which are error partners.
struct Layout {
    const Table& golden;
    std::set<std::string> error_columns;
    int power = -1, passed = -1, error = -1, expected = -1;

    Layout(const Table& table, const Options& options) : golden(table) {
        for (const auto& c : golden.columns)
            if (index(error_partner(c, options)) >= 0)
                error_columns.insert(error_partner(c, options));
        power = index("power");
        passed = index("passed");
        error = index("error");
        expected = index("expected");
    }
    int index(const std::string& c) const {
        const auto it = std::find(golden.columns.begin(), golden.columns.end(), c);
        return it == golden.columns.end() ? -1 : static_cast<int>(it - golden.columns.begin());
    }
    bool statistical(const std::string& column, const Options& options) const {
        return options.mode == "statistical" &&
               ((options.error_blocks > 1 && error_columns.count(column)) ||
                index(error_partner(column, options)) >= 0);
    }
    double cell(std::size_t r, int c) const {
        return c >= 0 && static_cast<std::size_t>(c) < golden.cells[r].size()
                   ? parse(golden.cells[r][static_cast<std::size_t>(c)])
                   : std::nan("");
    }
    // A checks-table row compared by `passed` (and `power`) alone: a power check, or a score.
    bool passed_only_row(std::size_t r) const {
        if (passed < 0) return false;
        const bool power_check = cell(r, power) == 1.0;
        const bool score = cell(r, error) == 1.0 && cell(r, expected) == 0.0;
        return power_check || score;
    }
};

struct Verdict {
    bool same = true;
    double z = std::nan(""); // the cell's z where it is compared statistically
    std::string detail;
};

Verdict compare_cell(const Table& fresh, const Layout& layout, std::size_t r, std::size_t c,
                     const Options& options, double z_max) {
    const Table& golden = layout.golden;
    const std::string& column = golden.columns[c];
    const std::string &a = fresh.cells[r][c], &b = golden.cells[r][c];
    const double x = parse(a), y = parse(b);
    const bool both_nan = std::isnan(x) && std::isnan(y);
    Verdict v;
    if (options.mode == "exact" || (both_nan && a == b)) {
        v.same = a == b;
    } else if (options.mode == "statistical" && options.error_blocks > 1 &&
               layout.error_columns.count(column)) {
        // log of a standard-error estimate from R blocks of kurtosis K: sd
        // sqrt((K-1)/(4(R-1))), 1/sqrt(2(R-1)) for Gaussian blocks; two such.
        const double kurtosis = by_prefix(options.kurtosis_prefix, column, 3.0);
        const double sd = std::sqrt(2.0 * (kurtosis - 1.0) / (4.0 * (options.error_blocks - 1)));
        v.z = (x > 0.0 && y > 0.0) ? std::log(x / y) / sd
                                   : (x == y ? 0.0 : std::numeric_limits<double>::infinity());
        v.same = x == y || std::fabs(v.z) <= z_max || both_nan;
        v.detail = "error estimates, log ratio z = " + std::to_string(v.z) + ", threshold " +
                   std::to_string(z_max);
    } else if (const int e = layout.index(error_partner(column, options));
               options.mode == "statistical" && e >= 0) {
        v.z = (x - y) / std::hypot(parse(fresh.cells[r][e]), parse(golden.cells[r][e]));
        if (x == y) v.z = 0.0;
        v.same = x == y || std::fabs(v.z) <= z_max || both_nan;
        v.detail = "z = " + std::to_string(v.z) + ", threshold " + std::to_string(z_max);
    } else {
        const auto it = options.tolerance_of.find(column);
        const auto tol = it != options.tolerance_of.end()
                             ? it->second
                             : std::pair{options.abs_tolerance, options.rel_tolerance};
        v.same = a == b || std::fabs(x - y) <= tol.first + tol.second * std::fabs(y) || both_nan;
        v.detail = "tolerance " + std::to_string(tol.first) + " + " + std::to_string(tol.second) +
                   " |old|";
    }
    return v;
}

// The statistical cells and columns of the golden tables (for the Bonferroni thresholds).
std::pair<std::size_t, std::size_t> count_statistical(const std::vector<Table>& golden,
                                                      const Options& options) {
    std::size_t cells = 0, columns = 0;
    for (const Table& table : golden) {
        const Layout layout(table, options);
        for (const auto& column : table.columns)
            if (!options.skipped.count(column) && layout.statistical(column, options)) {
                cells += table.cells.size();
                columns += table.cells.size() > 1 && layout.passed < 0 ? 1 : 0;
            }
    }
    return {cells, columns};
}

struct Tally {
    std::size_t differences = 0, compared = 0, edge_skipped = 0;
};

// The sum of z^2 of one column against its chi^2 threshold; prints and counts a difference.
void chi_square_check(const std::string& name, const std::string& column,
                      const std::vector<double>& z, const Options& options, double rate,
                      Tally& tally) {
    if (z.size() < 2) return;
    double sum = 0.0;
    for (const double v : z) sum += v * v;
    // A prefix qualified by its table ("table.tsv:PREFIX") before an unqualified one.
    const double k = std::min(by_prefix(options.rows_per_dof, name + ":" + column,
                                        by_prefix(options.rows_per_dof, column, 1.0)),
                              static_cast<double>(z.size()));
    const double dof = static_cast<double>(z.size()) / k;
    const double limit = k * gsl_cdf_chisq_Qinv(rate, dof);
    if (options.chi_square_report)
        std::printf("chi2\t%s\t%s\t%zu\t%.6g\t%.6g\t%.6g\n", name.c_str(), column.c_str(), z.size(),
                    sum, k, limit);
    if (sum <= limit) return;
    ++tally.differences;
    std::printf("%s column %s: sum of z^2 over %zu rows %.1f > %.1f (%g chi^2 with %.1f degrees "
                "of freedom at p = %.2g): a coherent shift\n",
                name.c_str(), column.c_str(), z.size(), sum, limit, k, dof, rate);
}

// Row r of the two tables, cell by cell; each finite z joins its column's list.
void compare_row(const std::string& name, const Table& fresh, const Table& golden,
                 const Layout& layout, std::size_t r, const Options& options, double z_max,
                 std::vector<std::vector<double>>& column_z, Tally& tally) {
    const bool passed_only = layout.passed_only_row(r);
    const bool edge = r == 0 || r + 1 == golden.cells.size();
    for (std::size_t c = 0; c < golden.columns.size(); ++c) {
        const std::string& column = golden.columns[c];
        if (options.skipped.count(column) || c >= golden.cells[r].size() ||
            c >= fresh.cells[r].size())
            continue;
        if (passed_only && static_cast<int>(c) != layout.passed &&
            static_cast<int>(c) != layout.power)
            continue;
        if (options.edge_nan && edge &&
            (std::isnan(parse(fresh.cells[r][c])) || std::isnan(parse(golden.cells[r][c])))) {
            ++tally.edge_skipped;
            continue;
        }
        ++tally.compared;
        const Verdict v = compare_cell(fresh, layout, r, c, options, z_max);
        if (std::isfinite(v.z)) column_z[c].push_back(v.z);
        if (!v.same) {
            ++tally.differences;
            std::printf("%s row %zu column %s: new %s, golden %s (%s)\n", name.c_str(), r + 1,
                        column.c_str(), fresh.cells[r][c].c_str(), golden.cells[r][c].c_str(),
                        v.detail.empty() ? "exact" : v.detail.c_str());
        }
    }
}

void compare_table(const std::string& name, const Table& fresh, const Table& golden,
                   const Options& options, double z_max, double column_rate, Tally& tally) {
    if (fresh.columns != golden.columns) {
        std::printf("%s: columns differ\n", name.c_str());
        ++tally.differences;
        return;
    }
    if (fresh.cells.size() != golden.cells.size()) {
        std::printf("%s: %zu rows, golden has %zu\n", name.c_str(), fresh.cells.size(),
                    golden.cells.size());
        ++tally.differences;
        return;
    }
    const Layout layout(golden, options);
    std::vector<std::vector<double>> column_z(golden.columns.size());
    for (std::size_t r = 0; r < golden.cells.size(); ++r)
        compare_row(name, fresh, golden, layout, r, options, z_max, column_z, tally);
    if (layout.passed >= 0) return; // a checks table: its rows are different quantities
    for (std::size_t c = 0; c < golden.columns.size(); ++c)
        if (!options.skipped.count(golden.columns[c]) &&
            layout.statistical(golden.columns[c], options))
            chi_square_check(name, golden.columns[c], column_z[c], options, column_rate, tally);
}

// OLD/compare.toml, parsed, with the one way its fields fail.
struct CompareFile {
    fs::path path;
    toml::table file;

    [[noreturn]] void fail(const std::string& field, const std::string& range) const {
        throw gfdr::ConfigError(path.string() + ": " + field + ": expected " + range);
    }
    void check_known_keys() const {
        static const std::set<std::string> known{"error_blocks", "edge_nan", "skip",
                                                 "partner",      "kurtosis", "rows_per_dof"};
        for (const auto& [key, value] : file)
            if (!known.count(std::string(key.str())))
                fail(std::string(key.str()),
                     "one of error_blocks, edge_nan, skip, partner, kurtosis, rows_per_dof");
    }
    // {PREFIX = K} with K >= minimum.
    void read_prefix_table(const char* key, double minimum,
                           std::vector<std::pair<std::string, double>>& out) const {
        if (!file.contains(key)) return;
        const toml::table* t = file[key].as_table();
        if (!t) fail(key, "a table {PREFIX = K}");
        for (const auto& [prefix, value] : *t) {
            const auto v = value.value<double>();
            if (!v || !(*v >= minimum) || std::isinf(*v))
                fail(std::string(key) + "." + std::string(prefix.str()),
                     "a number in [" + std::to_string(minimum) + ", inf)");
            out.emplace_back(std::string(prefix.str()), *v);
        }
    }
    void read_skip(std::set<std::string>& skipped) const {
        if (!file.contains("skip")) return;
        const toml::array* a = file["skip"].as_array();
        if (!a) fail("skip", "an array of column names");
        for (const auto& v : *a) {
            const auto name = v.value<std::string>();
            if (!name) fail("skip", "an array of column names");
            skipped.insert(*name);
        }
    }
    void read_partners(std::map<std::string, std::string>& partner_of) const {
        if (!file.contains("partner")) return;
        const toml::table* t = file["partner"].as_table();
        if (!t) fail("partner", "a table {COLUMN = \"ERROR_COLUMN\"}");
        for (const auto& [column, value] : *t) {
            const auto error = value.value<std::string>();
            if (!error || error->empty())
                fail("partner." + std::string(column.str()), "an error column's name");
            partner_of[std::string(column.str())] = *error;
        }
    }
};

// The options of OLD/compare.toml (see the header). Throws ConfigError naming the field and its
// valid range.
void read_compare_file(const fs::path& path, Options& options) {
    CompareFile f{path, {}};
    try {
        f.file = toml::parse_file(path.string());
    } catch (const toml::parse_error& error) {
        throw gfdr::ConfigError(path.string() + ": " + std::string(error.description()));
    }
    f.check_known_keys();
    if (f.file.contains("error_blocks")) {
        const auto r = f.file["error_blocks"].value<std::int64_t>();
        if (!r || *r < 0) f.fail("error_blocks", "an integer >= 0");
        options.error_blocks = static_cast<int>(*r);
    }
    if (f.file.contains("edge_nan")) {
        const auto b = f.file["edge_nan"].value<bool>();
        if (!b) f.fail("edge_nan", "true or false");
        options.edge_nan = *b;
    }
    f.read_skip(options.skipped);
    f.read_partners(options.partner_of);
    f.read_prefix_table("kurtosis", 1.0, options.kurtosis_prefix);
    f.read_prefix_table("rows_per_dof", 1.0, options.rows_per_dof);
}

// The file's options with the command line's added: flags and lists add, a value set on the
// command line (error_blocks, mode, tolerances, rates) replaces the file's.
void merge_command_line(Options& file, const Options& command_line) {
    const Options defaults;
    if (command_line.error_blocks != defaults.error_blocks)
        file.error_blocks = command_line.error_blocks;
    file.edge_nan = file.edge_nan || command_line.edge_nan;
    file.chi_square_report = command_line.chi_square_report;
    file.mode = command_line.mode;
    file.abs_tolerance = command_line.abs_tolerance;
    file.rel_tolerance = command_line.rel_tolerance;
    file.false_rate = command_line.false_rate;
    file.tolerance_of = command_line.tolerance_of;
    file.skipped.insert(command_line.skipped.begin(), command_line.skipped.end());
    for (const auto& [column, error] : command_line.partner_of) file.partner_of[column] = error;
    // Earlier entries win in by_prefix: the command line's first.
    file.kurtosis_prefix.insert(file.kurtosis_prefix.begin(), command_line.kurtosis_prefix.begin(),
                                command_line.kurtosis_prefix.end());
    file.rows_per_dof.insert(file.rows_per_dof.begin(), command_line.rows_per_dof.begin(),
                             command_line.rows_per_dof.end());
}

[[noreturn]] void bad_option(const std::string& option, const std::string& value,
                             const std::string& expected) {
    throw gfdr::ConfigError("--" + option + " " + value + ": expected " + expected);
}

// Each "PREFIX=K" of --NAME, K >= 1.
std::vector<std::pair<std::string, double>> prefix_values(const std::vector<std::string>& texts,
                                                          const std::string& option) {
    std::vector<std::pair<std::string, double>> out;
    for (const auto& text : texts) {
        const auto value = prefix_value(text, 1.0);
        if (!value) bad_option(option, text, "PREFIX=K with K in [1, inf)");
        out.push_back(*value);
    }
    return out;
}

// The per-column options given as COLUMN=ABS,REL and COLUMN=ERROR_COLUMN.
void column_options(const std::vector<std::string>& tolerances,
                    const std::vector<std::string>& partners, Options& options) {
    for (const auto& t : tolerances) {
        const auto eq = t.find('='), comma = t.find(',');
        const double abs =
            comma == std::string::npos ? NAN : parse(t.substr(eq + 1, comma - eq - 1));
        const double rel = comma == std::string::npos ? NAN : parse(t.substr(comma + 1));
        if (eq == std::string::npos || comma < eq || !(abs >= 0) || !(rel >= 0))
            bad_option("tolerance", t, "COLUMN=ABS,REL (ABS, REL >= 0)");
        options.tolerance_of[t.substr(0, eq)] = {abs, rel};
    }
    for (const auto& p : partners) {
        const auto eq = p.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == p.size())
            bad_option("partner", p, "COLUMN=ERROR_COLUMN");
        options.partner_of[p.substr(0, eq)] = p.substr(eq + 1);
    }
}

// Parses the command line into options; returns an exit code when there is nothing to compare.
std::optional<int> parse_options(int argc, char** argv, Options& options, std::string& new_path,
                                 std::string& old_path) {
    CLI::App app{"Compare verify/simulate/analyze tables with golden data"};
    std::vector<std::string> tolerances, skips, partners, kurtoses, rows_per_dof;
    app.add_option("new", new_path, "new output folder or .tsv")->required();
    app.add_option("old", old_path, "golden folder or .tsv")->required();
    app.add_option("--mode", options.mode, "statistical (default), tolerance or exact")
        ->check(CLI::IsMember({"statistical", "tolerance", "exact"}));
    app.add_option("--abs", options.abs_tolerance, "default absolute tolerance");
    app.add_option("--rel", options.rel_tolerance, "default relative tolerance");
    app.add_option("--tolerance", tolerances, "COLUMN=ABS,REL for one column");
    app.add_option("--skip", skips, "a column not to compare (derived quantities such as z)");
    app.add_option("--partner", partners,
                   "COLUMN=ERROR: ERROR holds COLUMN's standard error (when not COLUMN_error)");
    app.add_option("--z-false-rate", options.false_rate,
                   "statistical mode: total false-failure rate")
        ->check(CLI::Range(1e-300, 1.0));
    app.add_flag("--edge-nan", options.edge_nan,
                 "the first and last rows may be NaN on one side (a data-dependent grid's ends)");
    app.add_option("--error-blocks", options.error_blocks,
                   "statistical mode: the errors come from at least R independent blocks "
                   "(compare X_error columns statistically; 0: by tolerance)")
        ->check(CLI::Range(0, 1 << 30));
    app.add_option("--kurtosis", kurtoses,
                   "PREFIX=K: error columns starting with PREFIX come from block values of "
                   "kurtosis K (default 3, Gaussian)");
    app.add_flag("--chi2-report", options.chi_square_report,
                 "print every column's chi^2 test (table, column, rows, sum of z^2, rows per "
                 "degree of freedom, limit)");
    app.add_option("--rows-per-dof", rows_per_dof,
                   "PREFIX=K: columns starting with PREFIX are correlated over about K rows "
                   "(their chi^2 test counts one degree of freedom per K rows)");
    gfdr::program::add_version_flag(app);
    if (const auto code = gfdr::program::parse(app, argc, argv, "golden-diff")) return code;
    column_options(tolerances, partners, options);
    options.kurtosis_prefix = prefix_values(kurtoses, "kurtosis");
    options.rows_per_dof = prefix_values(rows_per_dof, "rows-per-dof");
    options.skipped.insert(skips.begin(), skips.end());
    return std::nullopt;
}

// The pairs of tables to compare: every .tsv of OLD against NEW's of the same name, or one pair.
std::vector<std::pair<fs::path, fs::path>> table_pairs(const std::string& new_path,
                                                       const std::string& old_path) {
    std::vector<std::pair<fs::path, fs::path>> pairs;
    if (fs::is_directory(old_path)) {
        for (const auto& entry : fs::directory_iterator(old_path))
            if (entry.path().extension() == ".tsv")
                pairs.emplace_back(fs::path(new_path) / entry.path().filename(), entry.path());
        std::sort(pairs.begin(), pairs.end());
    } else {
        pairs.emplace_back(new_path, old_path);
    }
    if (pairs.empty()) throw gfdr::ConfigError(old_path + ": no .tsv tables to compare");
    return pairs;
}

int compare(const std::vector<std::pair<fs::path, fs::path>>& pairs, const Options& options) {
    std::vector<Table> fresh, golden;
    for (const auto& [n, o] : pairs) {
        fresh.push_back(read_table(n));
        golden.push_back(read_table(o));
    }
    // Half the false-failure rate for the cells, half for the columns' chi^2.
    const auto [cells, columns] = count_statistical(golden, options);
    const double z_max =
        inverse_normal_tail(options.false_rate / (4.0 * std::max<std::size_t>(1, cells)));
    const double column_rate = options.false_rate / (2.0 * std::max<std::size_t>(1, columns));
    Tally tally;
    for (std::size_t t = 0; t < pairs.size(); ++t)
        compare_table(pairs[t].second.filename().string(), fresh[t], golden[t], options, z_max,
                      column_rate, tally);
    std::printf("golden-diff: %zu tables, %zu cells compared (%s mode), %zu differences",
                pairs.size(), tally.compared, options.mode.c_str(), tally.differences);
    if (options.edge_nan)
        std::printf(", %zu NaN end-row cells skipped (--edge-nan)", tally.edge_skipped);
    std::printf("\n");
    return tally.differences == 0 ? 0 : 1;
}

} // namespace

int main(int argc, char** argv) {
    Options options;
    std::string new_path, old_path;
    return gfdr::program::run("golden-diff", [&] {
        if (const auto code = parse_options(argc, argv, options, new_path, old_path)) return *code;
        if (const fs::path file = fs::path(old_path) / "compare.toml";
            fs::is_directory(old_path) && fs::exists(file)) {
            Options from_file;
            read_compare_file(file, from_file);
            merge_command_line(from_file, options);
            options = from_file;
        }
        return compare(table_pairs(new_path, old_path), options);
    });
}
