// Every number a run writes for its user carries its unit (issue 18, defect 8): the CSV columns
// are named with theirs (time_gyr, forcing_fx_dyn) and result.json lists the unit of each
// dimensional field under "units". An astro scene's outputs are in its own units, not the
// solver's internal ones (a 0.3 Gyr flight is written 0.3, not 0.000307).
#include "remora/spec/output_units.hpp"
#include "remora/spec/units.hpp"
#include "support/solver_process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace remora {
namespace {

namespace fs = std::filesystem;

TEST(OutputUnits, AstroFactorsTurnInternalValuesIntoTheSceneUnits) {
    const OutputUnits astro(UnitSystemName::astro);
    // 1 Mpc / (km/s) is 977.79 Gyr; internal masses are 1e10 Msun.
    EXPECT_NEAR(astro.factor(Quantity::time), 977.7922216807891, 1e-10);
    EXPECT_EQ(astro.factor(Quantity::mass), 1e10);
    EXPECT_EQ(astro.factor(Quantity::length), 1.0);
    EXPECT_EQ(astro.factor(Quantity::velocity), 1.0);
    // erg = g (cm/s)^2 and dyn = g cm/s^2 from 1e10 Msun, km/s and the internal time.
    EXPECT_NEAR(astro.factor(Quantity::energy) / (1e10 * units::grams_per_msun * 1e10), 1.0, 1e-15);
    EXPECT_NEAR(astro.factor(Quantity::force) * units::internal_time_s /
                    (1e10 * units::grams_per_msun * 1e5),
                1.0, 1e-15);
    EXPECT_EQ(astro.column("time", Quantity::time), "time_gyr");
    EXPECT_EQ(astro.column("forcing_fx", Quantity::force), "forcing_fx_dyn");
    EXPECT_EQ(astro.name(Quantity::density), "Msun/Mpc^3");
}

TEST(OutputUnits, CodeUnitsAreNamedAndLeftAlone) {
    const OutputUnits code(UnitSystemName::code);
    for (const Quantity quantity :
         {Quantity::time, Quantity::length, Quantity::mass, Quantity::energy, Quantity::force})
        EXPECT_EQ(code.factor(quantity), 1.0);
    EXPECT_EQ(code.column("time", Quantity::time), "time_code");
    nlohmann::json record = {{"time", 0.2}, {"steps", 10}};
    express_in_output_units(record, code);
    EXPECT_EQ(record["time"], 0.2);
    EXPECT_EQ(record["units"], (nlohmann::json{{"/time", "code"}}));
}

TEST(OutputUnits, ARecordIsConvertedFieldByFieldAndAbsentFieldsStayAbsent) {
    nlohmann::json record = {{"time", 0.001},
                             {"conservation", {{"momentum_initial", {1.0, 2.0, 0.0}}}},
                             {"drag", {{"clump_mass", 17.0}, {"r_eff", 0.08}}}};
    express_in_output_units(record, OutputUnits(UnitSystemName::astro));
    EXPECT_NEAR(record["time"].get<double>(), 0.9777922216807891, 1e-13);
    EXPECT_EQ(record["drag"]["clump_mass"], 1.7e11);
    EXPECT_EQ(record["drag"]["r_eff"], 0.08);
    EXPECT_EQ(record["conservation"]["momentum_initial"], (nlohmann::json{1e10, 2e10, 0.0}));
    EXPECT_EQ(record["units"]["/drag/clump_mass"], "Msun");
    EXPECT_EQ(record["units"]["/conservation/momentum_initial"], "Msun km/s");
    EXPECT_FALSE(record.contains(nlohmann::json::json_pointer("/drag/force")));
    EXPECT_FALSE(record["units"].contains("/drag/force/mean"));
}

// The numbers of a result record that are not dimensional quantities: counts, ratios, flags
// and the fields whose name gives their unit. Anything else must be listed under "units".
bool pure_number(const std::string& pointer) {
    static const std::set<std::string> pure = {"/particles",
                                               "/steps",
                                               "/particle_updates",
                                               "/pair_interactions",
                                               "/neighbour_list_builds",
                                               "/threads",
                                               "/wall_time_s",
                                               "/ns_per_particle_update",
                                               "/conservation/energy_relative_drift",
                                               "/conservation/momentum_relative_change",
                                               "/drag/mach",
                                               "/drag/r_eff_over_h_clump",
                                               "/drag/r_eff_over_h_hot",
                                               "/drag/r_eff_over_h_ij",
                                               "/drag/fit/points",
                                               "/drag/fit/residual_rms",
                                               "/drag/fit/lag1_autocorrelation",
                                               "/drag/fit_window_sensitivity/shorter",
                                               "/drag/fit_window_sensitivity/longer",
                                               "/drag/force/samples",
                                               "/drag/force/block_size",
                                               "/initial_conditions/medium_particles",
                                               "/initial_conditions/removed_medium_particles",
                                               "/initial_conditions/clump/relaxation_steps",
                                               "/initial_conditions/glass/density_scatter",
                                               "/initial_conditions/glass/neighbour_mean",
                                               "/initial_conditions/glass/neighbour_spread",
                                               "/initial_conditions/glass/relaxation_steps",
                                               "/drag/remoras/path/particle_id"};
    // The remora counts and their rules (a radius in h_hot, a speed fraction of V).
    return pure.contains(pointer) || pointer.starts_with("/drag/remoras/final") ||
           pointer.starts_with("/drag/remoras/max") || pointer.starts_with("/drag/remoras/mean") ||
           pointer.starts_with("/drag/remoras/radius_h_hot") ||
           pointer.starts_with("/drag/remoras/speed_fraction") ||
           pointer.starts_with("/drag/remoras/variants/");
}

void collect_numbers(const nlohmann::json& value, const std::string& pointer,
                     std::vector<std::string>& numbers) {
    if (value.is_object()) {
        for (const auto& [key, child] : value.items())
            if (key != "units") collect_numbers(child, pointer + "/" + key, numbers);
    } else if (value.is_array()) {
        // A vector's pointer is the array's; an array of records keeps the index.
        if (!value.empty() && value.front().is_number()) {
            numbers.push_back(pointer);
            return;
        }
        for (std::size_t i = 0; i < value.size(); ++i)
            collect_numbers(value[i], pointer + "/" + std::to_string(i), numbers);
    } else if (value.is_number()) {
        numbers.push_back(pointer);
    }
}

std::string first_line(const fs::path& file) {
    std::ifstream stream(file);
    std::string line;
    std::getline(stream, line);
    return line;
}

std::vector<std::string> columns_of(const fs::path& file) {
    std::vector<std::string> columns;
    std::istringstream header(first_line(file));
    for (std::string column; std::getline(header, column, ',');)
        columns.push_back(column);
    return columns;
}

// The last value of a column of a CSV file.
double last_value(const fs::path& file, const std::string& column) {
    const std::vector<std::string> columns = columns_of(file);
    const auto at = std::find(columns.begin(), columns.end(), column) - columns.begin();
    std::ifstream stream(file);
    std::string line, last;
    while (std::getline(stream, line))
        if (!line.empty()) last = line;
    std::istringstream fields(last);
    std::string field;
    for (long i = 0; i <= at; ++i)
        std::getline(fields, field, ',');
    return std::stod(field);
}

nlohmann::json read_json(const fs::path& file) {
    std::ifstream stream(file);
    return nlohmann::json::parse(stream);
}

class RunOutputs : public ::testing::TestWithParam<const char*> {
protected:
    void SetUp() override {
        root = fs::temp_directory_path() /
               ("remora_output_units_" + std::to_string(getpid()) + "_" + GetParam());
        fs::remove_all(root);
        fs::create_directories(root);
        nlohmann::json scene =
            read_json(fs::path(REMORA_SOURCE_DIR) / "tests/fixtures/small_drag_scene.json");
        scene.erase("$schema");
        scene["clump_mode"] = GetParam();
        std::ofstream(root / "scene.json") << scene.dump(2);
        const auto outcome = testing::run_solver(
            {"run", (root / "scene.json").string(), "--out", (root / "run").string(), "--quiet"});
        ASSERT_EQ(outcome.exit_code, 0) << outcome.error_output;
        run = root / "run";
        result = read_json(run / "result.json");
    }
    void TearDown() override { fs::remove_all(root); }

    fs::path root, run;
    nlohmann::json result;
};

TEST_P(RunOutputs, EveryCsvColumnIsNamedWithItsUnit) {
    const std::set<std::string> unitless = {"step", "remoras", "remora", "correlation"};
    const std::vector<std::string> suffixes = {"_gyr",       "_mpc", "_km_s", "_msun",
                                               "_msun_km_s", "_erg", "_dyn"};
    for (const char* file : {"series.csv", "clump.csv", "radial.csv", "remora_path.csv"})
        for (const std::string& column : columns_of(run / file)) {
            if (unitless.contains(column)) continue;
            const bool named = std::any_of(suffixes.begin(), suffixes.end(),
                                           [&](const auto& s) { return column.ends_with(s); });
            EXPECT_TRUE(named) << file << ": column '" << column << "' does not name its unit";
        }
}

TEST_P(RunOutputs, EveryDimensionalNumberOfTheResultHasItsUnit) {
    ASSERT_TRUE(result.contains("units"));
    std::vector<std::string> numbers;
    collect_numbers(result, "", numbers);
    for (const std::string& pointer : numbers) {
        if (pure_number(pointer)) continue;
        EXPECT_TRUE(result["units"].contains(pointer))
            << pointer << " is a dimensional number without a unit in result.json";
    }
    for (const auto& [pointer, unit] : result["units"].items()) {
        EXPECT_TRUE(result.contains(nlohmann::json::json_pointer(pointer))) << pointer;
    }
}

TEST_P(RunOutputs, TimesAndMassesAreInTheSceneUnits) {
    const nlohmann::json scene = read_json(run / "resolved.json");
    // The run ends at the scene's t_end, in Gyr in the scene and in every output.
    const double t_end_gyr = scene["integrator"]["t_end"].get<double>();
    EXPECT_NEAR(result["time"].get<double>(), t_end_gyr, 1e-9 * t_end_gyr);
    EXPECT_EQ(result["units"]["/time"], "Gyr");
    EXPECT_NEAR(last_value(run / "series.csv", "time_gyr"), t_end_gyr, 1e-9 * t_end_gyr);
    EXPECT_NEAR(last_value(run / "clump.csv", "time_gyr"), t_end_gyr, 1e-9 * t_end_gyr);
    // The clump's mass in Msun is its particles' (the scene gives each in Msun).
    const auto& clump = scene["initial_conditions"]["clump"];
    const double clump_mass =
        clump["particles"].get<double>() * clump["particle_mass"].get<double>();
    EXPECT_NEAR(result["drag"]["clump_mass"].get<double>(), clump_mass, 1e-9 * clump_mass);
    // The gas mass in series.csv is the medium's and the clump's, in Msun.
    const auto& made = result["initial_conditions"];
    const double gas_mass =
        made["medium_particles"].get<double>() * made["medium_particle_mass"].get<double>() +
        clump_mass;
    EXPECT_NEAR(last_value(run / "series.csv", "mass_msun"), gas_mass, 1e-9 * gas_mass);
}

INSTANTIATE_TEST_SUITE_P(DragModes, RunOutputs, ::testing::Values("free", "constant_velocity"));

} // namespace
} // namespace remora
