#pragma once
// The batch script of a campaign's job array, rendered from campaign/templates/
// array.sbatch.in: the template holds the script, this fills in its @NAME@ placeholders.
#include "remora_campaign/slurm_resources.hpp"

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>

namespace remora::campaign {

// The template this build ships (campaign/templates/array.sbatch.in).
std::filesystem::path default_array_template();

struct ArrayScript {
    std::string job_name;
    std::size_t tasks = 0; // array indices 1..tasks, index k running line k of tasks_file
    SlurmResources resources;
    std::filesystem::path tasks_file;
    std::filesystem::path solver;
    std::filesystem::path work_directory; // WORK: each job in WORK/<id>
    std::filesystem::path log;            // the tasks' own output; %A and %a as sbatch has them
};

// "remora-<campaign>-<database file stem>": which campaign and which database an array in
// the queue belongs to. Characters Slurm or a shell might misread become '_'.
std::string slurm_job_name(const std::string& campaign, const std::filesystem::path& database);

// Replaces each @NAME@ (capitals, digits and underscores) of text by values.at(NAME); other
// @ signs are left alone. Throws std::runtime_error naming source for a placeholder without
// a value.
std::string fill_template(const std::string& text, const std::map<std::string, std::string>& values,
                          const std::string& source);

// The template file filled in for this array. Throws std::runtime_error when the template
// cannot be read or a path cannot be written into a script.
std::string array_script(const ArrayScript& script, const std::filesystem::path& template_file);

} // namespace remora::campaign
