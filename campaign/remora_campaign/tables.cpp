#include "remora_campaign/tables.hpp"

#include "remora/spec/schema.hpp"

#include <cmath>
#include <sstream>

namespace remora::campaign {

namespace {

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream stream(line);
    for (std::string cell; std::getline(stream, cell, ',');)
        cells.push_back(cell);
    return cells;
}

// The result column a paper column is compared with.
std::string result_column(const std::string& paper_column) {
    return paper_column == "r_eff_mpc" ? "r_eff" : paper_column;
}

// The axis value a paper cell stands for: mapped when the table says so, else the cell read
// as JSON (a number) or as a string.
nlohmann::json axis_value(const TableRowAxis& axis, const std::string& cell) {
    if (const auto found = axis.values.find(cell); found != axis.values.end()) return found->second;
    const auto parsed = nlohmann::json::parse(cell, nullptr, false);
    return parsed.is_discarded() ? nlohmann::json(cell) : parsed;
}

bool same_value(const nlohmann::json& a, const nlohmann::json& b) {
    if (a.is_number() && b.is_number()) return a.get<double>() == b.get<double>();
    return a == b;
}

std::string number(double value) {
    if (!std::isfinite(value)) return "";
    std::ostringstream text;
    text.precision(4);
    text << value;
    return text.str();
}

} // namespace

ComparisonTable comparison_table(const TableSpec& table, const std::string& paper_csv,
                                 const std::vector<ResultRow>& results) {
    std::istringstream lines(paper_csv);
    std::string header_line;
    std::getline(lines, header_line);
    const std::vector<std::string> header = split(header_line);
    std::vector<std::size_t> keys, quantities;
    for (std::size_t c = 0; c < header.size(); ++c)
        (table.rows.count(header[c]) ? keys : quantities).push_back(c);
    if (keys.size() != table.rows.size())
        throw SpecError(table.paper.string() + ": lacks a column the table's rows name");

    ComparisonTable comparison;
    std::ostringstream out;
    for (const std::size_t k : keys)
        out << header[k] << ',';
    for (std::size_t q = 0; q < quantities.size(); ++q) {
        const std::string& name = header[quantities[q]];
        out << name << "_paper," << name << "_remora," << name << "_scatter," << name
            << "_relative_difference" << (q + 1 < quantities.size() ? "," : "");
    }
    out << ",seeds\n";
    for (std::string line; std::getline(lines, line);) {
        if (line.empty()) continue;
        const std::vector<std::string> cells = split(line);
        std::vector<const ResultRow*> matching;
        for (const ResultRow& row : results) {
            bool match = true;
            for (const std::size_t k : keys) {
                const TableRowAxis& axis = table.rows.at(header[k]);
                match = match && row.coordinates.contains(axis.axis) &&
                        same_value(row.coordinates.at(axis.axis), axis_value(axis, cells[k]));
            }
            if (match) matching.push_back(&row);
        }
        std::string row_name;
        for (const std::size_t k : keys) {
            out << cells[k] << ',';
            row_name += (row_name.empty() ? "" : " ") + header[k] + "=" + cells[k];
        }
        if (matching.empty()) comparison.missing_rows.push_back(row_name);
        for (std::size_t q = 0; q < quantities.size(); ++q) {
            const std::string column = result_column(header[quantities[q]]);
            double sum = 0.0, sum_squares = 0.0;
            std::size_t count = 0;
            for (const ResultRow* row : matching) {
                const auto& value =
                    row->values.contains(column) ? row->values.at(column) : nlohmann::json();
                if (!value.is_number()) continue;
                sum += value.get<double>();
                sum_squares += value.get<double>() * value.get<double>();
                ++count;
            }
            const double paper = std::stod(cells[quantities[q]]);
            const double mean = count ? sum / static_cast<double>(count) : NAN;
            const double scatter =
                count > 1 ? std::sqrt(std::max(0.0, (sum_squares - count * mean * mean) /
                                                        static_cast<double>(count - 1)))
                          : NAN;
            // A row no job matched says so: an empty cell would read as a measurement that
            // came out empty.
            out << cells[quantities[q]] << ',' << (matching.empty() ? "missing" : number(mean))
                << ',' << number(scatter) << ',' << number((mean - paper) / paper)
                << (q + 1 < quantities.size() ? "," : "");
        }
        out << ',' << matching.size() << '\n';
    }
    comparison.csv = out.str();
    return comparison;
}

} // namespace remora::campaign
