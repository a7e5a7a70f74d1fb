#pragma once
// A campaign spec (schemas/campaign.schema.json): a base scene, overrides, axes, and the
// table it feeds. Loading validates it, resolves the base scene with every default, and
// turns each grid point into a job whose id is the hash of its canonical scene.
#include "remora_campaign/grid.hpp"
#include "remora_campaign/slurm_resources.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace remora::campaign {

struct TableRowAxis {
    std::string axis;
    std::map<std::string, nlohmann::json> values; // paper value -> axis value; empty: same
};

struct TableSpec {
    std::filesystem::path paper;              // the study's CSV
    std::map<std::string, TableRowAxis> rows; // paper column -> axis
};

struct CampaignSpec {
    std::string name;
    std::filesystem::path file;
    nlohmann::json document;   // as written, for the database
    nlohmann::json base_scene; // resolved, overrides applied
    Presets presets;           // the spec's "presets" file, else study/presets.json
    std::vector<Axis> axes;
    bool zip = false;
    int jobs = 2;
    double timeout_s = 7200.0;
    std::optional<long long> memory_limit_mb; // local backend: each solver's address space
    SlurmResources slurm; // its time filled in from timeout_s when the spec gives none
    // Axis name -> values: the points taking one of them on every named axis are too costly
    // for a workstation, and run only with the Slurm backend. Empty: none.
    std::map<std::string, std::vector<nlohmann::json>> slurm_only;
    std::optional<TableSpec> table;
};

struct Job {
    std::string id;
    nlohmann::json coordinates;
    nlohmann::json scene; // resolved and canonical
};

// Whether job is one of the spec's slurm_only points.
bool is_slurm_only(const CampaignSpec& spec, const Job& job);

// A bare name that is not a file here is looked up in study/campaigns/.
std::filesystem::path find_campaign_file(const std::string& name);

// Throws remora::SpecError naming the file, the field and the reason.
CampaignSpec load_campaign(const std::filesystem::path& file);

// Every job of the grid, each scene validated as the solver would.
std::vector<Job> expand_jobs(const CampaignSpec& spec);

} // namespace remora::campaign
