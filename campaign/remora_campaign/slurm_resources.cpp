#include "remora_campaign/slurm_resources.hpp"

#include "remora/spec/schema.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <regex>

namespace remora::campaign {

namespace {

// The same patterns as the "slurm" object of schemas/campaign.schema.json, for the flags.
// Time: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS.
const std::regex time_pattern("^([0-9]+-)?[0-9]+(:[0-9]{1,2}){0,2}$");
const std::regex memory_pattern("^[0-9]+[KMGTkmgt]?$");
const std::regex partition_pattern("^[A-Za-z0-9_.,-]+$");

void require_match(const std::string& value, const std::regex& pattern, const std::string& flag,
                   const std::string& expected) {
    if (!value.empty() && !std::regex_match(value, pattern))
        throw SpecError(flag + " " + value + ": not " + expected);
}

} // namespace

SlurmResources merge(SlurmResources base, const SlurmResources& overrides) {
    if (!overrides.partition.empty()) base.partition = overrides.partition;
    if (!overrides.time.empty()) base.time = overrides.time;
    if (!overrides.mem_per_cpu.empty()) base.mem_per_cpu = overrides.mem_per_cpu;
    return base;
}

SlurmResources slurm_resources_from(const nlohmann::json& campaign_document) {
    SlurmResources resources;
    if (!campaign_document.contains("slurm")) return resources;
    const nlohmann::json& slurm = campaign_document.at("slurm");
    resources.partition = slurm.value("partition", resources.partition);
    resources.time = slurm.value("time", resources.time);
    resources.mem_per_cpu = slurm.value("mem_per_cpu", resources.mem_per_cpu);
    return resources;
}

std::string slurm_time_limit(double timeout_s) {
    const long minutes = std::max(1L, static_cast<long>(std::ceil(timeout_s / 60.0)));
    char text[32];
    if (minutes >= 24 * 60)
        std::snprintf(text, sizeof text, "%ld-%02ld:%02ld:00", minutes / (24 * 60),
                      minutes / 60 % 24, minutes % 60);
    else
        std::snprintf(text, sizeof text, "%02ld:%02ld:00", minutes / 60, minutes % 60);
    return text;
}

void validate_flags(const SlurmResources& flags) {
    require_match(flags.partition, partition_pattern, "--partition",
                  "a partition name (or a comma-separated list of them)");
    require_match(flags.time, time_pattern, "--time",
                  "a Slurm time (minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS)");
    require_match(flags.mem_per_cpu, memory_pattern, "--mem-per-cpu",
                  "a Slurm memory size (a whole number with an optional K, M, G or T)");
}

} // namespace remora::campaign
