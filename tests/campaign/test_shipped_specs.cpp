// The campaigns `make reproduce` runs: each loads, expands into valid scenes, and shares the
// runs it has in common with the others, so that a reproduction runs every scene once.
#include "remora_campaign/campaign_spec.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <string>

namespace {

namespace fs = std::filesystem;
using remora::campaign::expand_jobs;
using remora::campaign::Job;
using remora::campaign::load_campaign;

std::vector<Job> jobs_of(const std::string& name) {
    return expand_jobs(load_campaign(fs::path(REMORA_CAMPAIGN_SPECS_DIR) / (name + ".json")));
}

std::set<std::string> ids_of(const std::vector<Job>& jobs) {
    std::set<std::string> ids;
    for (const Job& job : jobs)
        ids.insert(job.id);
    return ids;
}

bool contains_all(const std::set<std::string>& outer, const std::set<std::string>& inner) {
    return std::includes(outer.begin(), outer.end(), inner.begin(), inner.end());
}

TEST(ShippedSpecs, EachExpandsIntoItsGrid) {
    const std::map<std::string, std::size_t> sizes = {{"table2", 27},
                                                      {"table3", 27},
                                                      {"mach_scan", 16},
                                                      {"symmetrisation", 4},
                                                      {"symmetrisation_free", 12},
                                                      {"clump_profile", 9},
                                                      {"scheme_choices", 4},
                                                      {"speed_drag", 24},
                                                      {"speed_sod", 27},
                                                      {"time_steps", 18},
                                                      {"clump_positions", 9},
                                                      {"scheme_space", 171},
                                                      {"scheme_space_cross", 36},
                                                      {"scheme_space_remedies", 72},
                                                      {"scheme_space_tables", 30},
                                                      {"time_steps_sedov", 2},
                                                      {"time_steps_sod", 2},
                                                      {"smoke", 4},
                                                      {"table2_weighted_count", 27},
                                                      {"table3_weighted_count", 27},
                                                      {"mach_scan_weighted_count", 16},
                                                      {"symmetrisation_weighted_count", 4},
                                                      {"symmetrisation_free_weighted_count", 12},
                                                      {"clump_profile_weighted_count", 9},
                                                      {"convergence", 45},
                                                      {"convergence_scatter", 18}};
    for (const auto& entry : fs::directory_iterator(REMORA_CAMPAIGN_SPECS_DIR)) {
        if (entry.path().extension() != ".json") continue;
        const std::string name = entry.path().stem().string();
        ASSERT_TRUE(sizes.contains(name)) << name << ": a shipped spec this test does not know";
        const std::vector<Job> jobs = jobs_of(name);
        EXPECT_EQ(jobs.size(), sizes.at(name)) << name;
        EXPECT_EQ(ids_of(jobs).size(), jobs.size()) << name << ": two points are one scene";
    }
}

TEST(ShippedSpecs, TheStudysSharedCellsAreOneRun) {
    const std::set<std::string> table2 = ids_of(jobs_of("table2"));
    const std::set<std::string> table3 = ids_of(jobs_of("table3"));
    std::set<std::string> shared;
    std::set_intersection(table2.begin(), table2.end(), table3.begin(), table3.end(),
                          std::inserter(shared, shared.begin()));
    EXPECT_EQ(shared.size(), 9u) << "the x1 row of Tables 2 and 3, three regimes x three seeds";

    std::set<std::string> arithmetic_free;
    for (const Job& job : jobs_of("symmetrisation_free"))
        if (job.coordinates["symmetrisation"] == "arithmetic") arithmetic_free.insert(job.id);
    EXPECT_EQ(arithmetic_free.size(), 3u);
    EXPECT_TRUE(contains_all(table2, arithmetic_free));

    const std::set<std::string> constant = ids_of(jobs_of("symmetrisation"));
    const std::set<std::string> profile = ids_of(jobs_of("clump_profile"));
    const std::set<std::string> scheme = ids_of(jobs_of("scheme_choices"));
    std::set<std::string> common;
    std::set_intersection(constant.begin(), constant.end(), profile.begin(), profile.end(),
                          std::inserter(common, common.begin()));
    ASSERT_EQ(common.size(), 1u) << "the arithmetic, compact, seed-1 Mach 1 run";
    EXPECT_TRUE(scheme.contains(*common.begin()));
}

// The convergence grid's x1, 100-particle cells are Table 2's seed-1 jobs (clump_particles at
// the base count changes nothing), and its scatter campaign shares its x1 cells.
TEST(ShippedSpecs, ConvergenceSharesTable2sCellsAndItsScatterCampaignsCells) {
    const std::set<std::string> table2 = ids_of(jobs_of("table2"));
    const std::vector<Job> grid = jobs_of("convergence");
    std::set<std::string> base_cells, x1_cells;
    for (const Job& job : grid) {
        if (job.coordinates["n_hot_factor"] != 1) continue;
        x1_cells.insert(job.id);
        if (job.coordinates["clump_particles"] == 100) base_cells.insert(job.id);
    }
    EXPECT_EQ(base_cells.size(), 3u);
    EXPECT_TRUE(contains_all(table2, base_cells));
    std::size_t shared = 0;
    for (const std::string& id : ids_of(jobs_of("convergence_scatter")))
        shared += x1_cells.contains(id);
    EXPECT_EQ(shared, 6u) << "3 regimes x the 100- and 800-particle clumps, seed 1";
}

// The scheme-space campaigns reuse scheme_space's runs wherever they hold the same point: the
// cross's single switches, the remedies without the floor and the floor alone, and the x1
// cells of the 18-cell campaign.
TEST(ShippedSpecs, SchemeSpaceCampaignsShareTheirCommonRuns) {
    const std::set<std::string> single = ids_of(jobs_of("scheme_space"));
    auto shared_with_single = [&](const char* name) {
        std::size_t shared = 0;
        for (const std::string& id : ids_of(jobs_of(name)))
            shared += single.contains(id);
        return shared;
    };
    EXPECT_EQ(shared_with_single("scheme_space_cross"), 27u)
        << "3 regimes x 3 schemes x 3 positions";
    EXPECT_EQ(shared_with_single("scheme_space_remedies"), 45u)
        << "3 regimes x (4 without the floor + the floor alone) x 3 positions";
    EXPECT_EQ(shared_with_single("scheme_space_tables"), 6u) << "3 regimes x 2 combinations, x1";
}

// The 18-cell campaign writes its media as the table presets make them.
TEST(ShippedSpecs, SchemeSpaceTablesMediaAreTheTablesMedia) {
    std::set<std::pair<long, double>> tables, scheme;
    for (const char* name : {"table2", "table3"})
        for (const Job& job : jobs_of(name))
            tables.insert({job.scene["initial_conditions"]["medium"]["particles"].get<long>(),
                           job.scene["initial_conditions"]["medium"]["overdensity"].get<double>()});
    for (const Job& job : jobs_of("scheme_space_tables"))
        scheme.insert({job.scene["initial_conditions"]["medium"]["particles"].get<long>(),
                       job.scene["initial_conditions"]["medium"]["overdensity"].get<double>()});
    EXPECT_EQ(scheme, tables);
}

// Each *_weighted_count twin ("extends") is its base campaign point for point under the
// kernel-weighted h rule: the same coordinates, scenes that differ in that field alone, and
// none of the base's jobs.
TEST(ShippedSpecs, WeightedCountTwinsAreTheirBaseUnderTheOtherRule) {
    for (const char* base : {"table2", "table3", "mach_scan", "symmetrisation",
                             "symmetrisation_free", "clump_profile"}) {
        const std::vector<Job> study = jobs_of(base);
        const std::vector<Job> twin = jobs_of(std::string(base) + "_weighted_count");
        ASSERT_EQ(twin.size(), study.size()) << base;
        for (std::size_t k = 0; k < study.size(); ++k) {
            EXPECT_EQ(twin[k].coordinates, study[k].coordinates) << base;
            EXPECT_EQ(study[k].scene["sph"]["smoothing_length_rule"], "neighbour_count") << base;
            nlohmann::json expected = study[k].scene;
            expected["sph"]["smoothing_length_rule"] = "weighted_count";
            EXPECT_EQ(twin[k].scene, expected) << base << " " << study[k].coordinates;
            EXPECT_NE(twin[k].id, study[k].id);
        }
    }
}

TEST(ShippedSpecs, MachScanPointsTravelTheSameDistance) {
    for (const Job& job : jobs_of("mach_scan")) {
        const double speed = job.scene["initial_conditions"]["clump"]["velocity"][0];
        const double t_end = job.scene["integrator"]["t_end"];
        const double transient = job.scene["measurement"]["transient"];
        EXPECT_NEAR(speed * t_end, 500.0 * 2.0, 1e-9) << job.coordinates;
        EXPECT_NEAR(speed * transient, 500.0 * 0.3, 1e-9) << job.coordinates;
    }
}

} // namespace
