#pragma once
// What each task of a campaign's Slurm job array asks for. The defaults are here; a
// campaign's optional "slurm" object overrides them, and `campaign run --partition --time
// --mem-per-cpu` override that.
#include <nlohmann/json.hpp>

#include <string>

namespace remora::campaign {

struct SlurmResources {
    std::string partition;          // empty: the cluster's default partition
    std::string time;               // Slurm's format; empty: the campaign's timeout_s
    std::string mem_per_cpu = "1G"; // the solver's runs are far below this
};

// Each field of `overrides` that is set replaces the one in `base`.
SlurmResources merge(SlurmResources base, const SlurmResources& overrides);

// The spec's "slurm" object (absent: the defaults). The schema has checked its fields.
SlurmResources slurm_resources_from(const nlohmann::json& campaign_document);

// A per-job timeout as a Slurm time limit (D-HH:MM:SS or HH:MM:SS), rounded up to a minute,
// Slurm's granularity, so that a task is never stopped earlier than the local backend would.
std::string slurm_time_limit(double timeout_s);

// Checks the values given as --partition, --time and --mem-per-cpu (empty: not given; the
// spec's own are checked by its schema, with the same patterns). They are written into the
// job script, so nothing sbatch would not take may get through. Throws remora::SpecError.
void validate_flags(const SlurmResources& flags);

} // namespace remora::campaign
