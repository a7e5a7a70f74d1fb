#pragma once
// The paper's tables rebuilt from the database: for every row of the study's CSV, the jobs
// whose grid coordinates match it, their mean over seeds, the scatter, and the relative
// difference from the paper's value.
#include "remora_campaign/campaign_spec.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace remora::campaign {

struct ResultRow {
    nlohmann::json coordinates; // the job's grid point
    nlohmann::json values;      // result columns by name (r_eff, r_eff_over_h_clump, ...)
};

struct ComparisonTable {
    std::string csv;
    // The rows no result matched ("mach=1/3 n_hot_factor=2"), their remora cells "missing".
    std::vector<std::string> missing_rows;
};

// paper_csv is the study's table as text. Columns named in table.rows identify a row; every
// other column is a quantity, compared with the result column of the same name (r_eff_mpc
// with r_eff). Throws SpecError when the CSV lacks a column the table names.
ComparisonTable comparison_table(const TableSpec& table, const std::string& paper_csv,
                                 const std::vector<ResultRow>& results);

} // namespace remora::campaign
