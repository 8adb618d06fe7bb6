#include "tsv_table.hpp"

#include "reference_engine/errors.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <stdexcept>

namespace gfdr::analysis {

const std::vector<double>& TsvTable::column(std::string_view name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::out_of_range("no column " + std::string(name));
    return columns[static_cast<std::size_t>(it - header.begin())];
}

namespace {

std::vector<std::string_view> split_tabs(std::string_view line) {
    std::vector<std::string_view> fields;
    std::size_t start = 0;
    while (true) {
        const std::size_t tab = line.find('\t', start);
        fields.push_back(line.substr(start, tab == std::string_view::npos ? tab : tab - start));
        if (tab == std::string_view::npos) break;
        start = tab + 1;
    }
    return fields;
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.remove_suffix(1);
    while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
    return s;
}

} // namespace

namespace {

void read_header(TsvTable& table, const std::vector<std::string_view>& fields,
                 std::span<const std::string_view> required_columns, const std::string& where) {
    for (std::string_view f : fields) table.header.emplace_back(trim(f));
    for (std::string_view required : required_columns)
        if (std::find(table.header.begin(), table.header.end(), required) == table.header.end())
            throw gfdr::ConfigError(where + "header lacks column '" + std::string(required) + "'");
    table.columns.resize(table.header.size());
}

void read_row(TsvTable& table, const std::vector<std::string_view>& fields,
              const std::string& where) {
    if (fields.size() != table.header.size())
        throw gfdr::ConfigError(where + "expected " + std::to_string(table.header.size()) +
                                " tab-separated fields, found " + std::to_string(fields.size()));
    for (std::size_t c = 0; c < fields.size(); ++c) {
        const std::string_view field = trim(fields[c]);
        double value = 0.0;
        const auto result = std::from_chars(field.data(), field.data() + field.size(), value);
        if (result.ec != std::errc() || result.ptr != field.data() + field.size())
            throw gfdr::ConfigError(where + "field " + std::to_string(c + 1) + " ('" +
                                    std::string(field) + "') of column '" + table.header[c] +
                                    "' is not a number");
        table.columns[c].push_back(value);
    }
}

} // namespace

TsvTable read_tsv_table(const std::filesystem::path& path,
                        std::span<const std::string_view> required_columns) {
    std::ifstream in(path);
    if (!in) throw gfdr::ConfigError(path.string() + ": cannot open (missing file?)");
    TsvTable table;
    std::string line;
    std::size_t line_number = 0;
    bool have_header = false;
    while (std::getline(in, line)) {
        ++line_number;
        const std::string_view view = trim(line);
        if (view.empty()) continue;
        if (view.front() == '#') {
            if (!have_header) table.comments.emplace_back(trim(view.substr(1)));
            continue;
        }
        const std::string where = path.string() + ":" + std::to_string(line_number) + ": ";
        if (have_header) {
            read_row(table, split_tabs(view), where);
        } else {
            read_header(table, split_tabs(view), required_columns, where);
            have_header = true;
        }
    }
    if (!have_header) throw gfdr::ConfigError(path.string() + ": no header line (empty table?)");
    return table;
}

std::string format_tsv_table(std::span<const std::string> comments,
                             std::span<const TableColumn> columns) {
    std::string out;
    for (const std::string& c : comments) out += "# " + c + "\n";
    const std::size_t rows = columns.empty() ? 0 : columns.front().values.size();
    for (std::size_t c = 0; c < columns.size(); ++c) {
        if (columns[c].values.size() != rows)
            throw std::invalid_argument("format_tsv_table: column '" + columns[c].name +
                                        "' has a different length");
        out += (c ? "\t" : "") + columns[c].name;
    }
    out += "\n";
    char buffer[64];
    for (std::size_t r = 0; r < rows; ++r) {
        for (std::size_t c = 0; c < columns.size(); ++c) {
            if (c) out += '\t';
            const auto result = std::to_chars(buffer, buffer + sizeof buffer, columns[c].values[r]);
            out.append(buffer, result.ptr);
        }
        out += '\n';
    }
    return out;
}

} // namespace gfdr::analysis
