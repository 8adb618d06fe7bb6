// Tab-separated tables as the engine writes them and `analyze` writes back: `#` comment lines,
// one header line of column names, then rows of numbers (any form std::from_chars accepts,
// including nan and inf).
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gfdr::analysis {

struct TsvTable {
    std::vector<std::string> comments; // without the leading '#'
    std::vector<std::string> header;
    std::vector<std::vector<double>> columns; // columns[c][row]
    std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
    // Throws std::out_of_range if absent.
    const std::vector<double>& column(std::string_view name) const;
};

// Throws ConfigError ("path:line: what") for a missing file, no header, a missing required
// column, a row with the wrong number of fields or a field that is not a number.
TsvTable read_tsv_table(const std::filesystem::path& path,
                        std::span<const std::string_view> required_columns);

struct TableColumn {
    std::string name; // with its unit, e.g. "omega[1/tau]"
    std::vector<double> values;
};

// Comment lines (each prefixed "# "), the header, and the rows; values in shortest round-trip
// form. Throws std::invalid_argument if the columns differ in length.
std::string format_tsv_table(std::span<const std::string> comments,
                             std::span<const TableColumn> columns);

} // namespace gfdr::analysis
