// The paper's table from fixture result rows: rows matched by grid coordinates (with the
// paper's "1/3" mapped to the regime axis's "mach_1/3"), means and scatter over seeds, and
// the relative difference from the paper.
#include "remora_campaign/tables.hpp"

#include <gtest/gtest.h>

namespace remora::campaign {
namespace {

TEST(ComparisonTable, MatchesTheExpectedCsv) {
    TableSpec table;
    table.paper = "paper.csv";
    table.rows["mach"] = {"mach", {{"1/3", "mach_1/3"}, {"1", "mach_1"}}};
    table.rows["n_hot_factor"] = {"n_hot_factor", {}};
    const std::string paper = "mach,n_hot_factor,r_eff_mpc,r_eff_over_h_ij\n"
                              "1/3,1,0.2,2.0\n"
                              "1,2,0.1,1.0\n";
    const std::vector<ResultRow> results = {
        {{{"mach", "mach_1/3"}, {"n_hot_factor", 1}, {"seed", 1}},
         {{"r_eff", 0.21}, {"r_eff_over_h_ij", 2.2}}},
        {{{"mach", "mach_1/3"}, {"n_hot_factor", 1}, {"seed", 2}},
         {{"r_eff", 0.23}, {"r_eff_over_h_ij", 2.4}}},
        {{{"mach", "mach_1"}, {"n_hot_factor", 1}, {"seed", 1}},
         {{"r_eff", 9.0}, {"r_eff_over_h_ij", 9.0}}},
        {{{"mach", "mach_1"}, {"n_hot_factor", 2}, {"seed", 1}},
         {{"r_eff", 0.08}, {"r_eff_over_h_ij", nullptr}}}};
    const std::string expected =
        "mach,n_hot_factor,r_eff_mpc_paper,r_eff_mpc_remora,r_eff_mpc_scatter,r_eff_mpc_relative_"
        "difference,r_eff_over_h_ij_paper,r_eff_over_h_ij_remora,r_eff_over_h_ij_scatter,r_eff_"
        "over_"
        "h_ij_relative_difference,seeds\n"
        "1/3,1,0.2,0.22,0.01414,0.1,2.0,2.3,0.1414,0.15,2\n"
        "1,2,0.1,0.08,,-0.2,1.0,,,,1\n";
    EXPECT_EQ(comparison_table(table, paper, results).csv, expected);
}

} // namespace
} // namespace remora::campaign
