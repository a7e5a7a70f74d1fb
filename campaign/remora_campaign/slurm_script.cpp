#include "remora_campaign/slurm_script.hpp"

#include <cctype>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace remora::campaign {

namespace fs = std::filesystem;

namespace {

bool is_placeholder_character(char c) {
    return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

// For the script's shell lines: one word whatever the path holds.
std::string shell_quoted(const std::string& text) {
    std::string quoted = "'";
    for (const char c : text)
        quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

// For an #SBATCH line, which sbatch splits itself: double quotes keep spaces, and nothing
// in sbatch's own syntax escapes a double quote or a newline.
std::string sbatch_quoted(const fs::path& path) {
    const std::string text = path.string();
    if (text.find_first_of("\"\n") != std::string::npos)
        throw std::runtime_error(text + ": a path with a double quote or a newline cannot be "
                                        "written into an #SBATCH line; use another --db");
    return "\"" + text + "\"";
}

std::string read_template(const fs::path& file) {
    std::ifstream stream(file);
    if (!stream) throw std::runtime_error(file.string() + ": cannot read the sbatch template");
    std::ostringstream text;
    text << stream.rdbuf();
    return text.str();
}

} // namespace

fs::path default_array_template() {
    return fs::path(REMORA_CAMPAIGN_TEMPLATES_DIR) / "array.sbatch.in";
}

std::string slurm_job_name(const std::string& campaign, const fs::path& database) {
    std::string name = "remora-" + campaign + "-" + database.stem().string();
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.')
            c = '_';
    return name;
}

std::string fill_template(const std::string& text, const std::map<std::string, std::string>& values,
                          const std::string& source) {
    std::string filled;
    std::size_t position = 0;
    for (;;) {
        const std::size_t open = text.find('@', position);
        if (open == std::string::npos) return filled + text.substr(position);
        std::size_t close = open + 1;
        while (close < text.size() && is_placeholder_character(text[close]))
            ++close;
        if (close == text.size() || text[close] != '@' || close == open + 1) { // a lone @
            filled += text.substr(position, open + 1 - position);
            position = open + 1;
            continue;
        }
        const std::string name = text.substr(open + 1, close - open - 1);
        const auto value = values.find(name);
        if (value == values.end())
            throw std::runtime_error(source + ": placeholder @" + name + "@ has no value");
        filled += text.substr(position, open - position) + value->second;
        position = close + 1;
    }
}

std::string array_script(const ArrayScript& script, const fs::path& template_file) {
    const SlurmResources& resources = script.resources;
    const std::map<std::string, std::string> values{
        {"JOB_NAME", script.job_name},
        {"ARRAY", "1-" + std::to_string(script.tasks)},
        {"TIME", resources.time},
        {"MEM_PER_CPU", resources.mem_per_cpu},
        {"PARTITION_LINE", resources.partition.empty()
                               ? "# no --partition: the cluster's default partition"
                               : "#SBATCH --partition=" + resources.partition},
        {"LOG", sbatch_quoted(script.log)},
        {"TASKS_FILE", shell_quoted(script.tasks_file.string())},
        {"SOLVER", shell_quoted(script.solver.string())},
        {"WORK", shell_quoted(script.work_directory.string())},
    };
    return fill_template(read_template(template_file), values, template_file.string());
}

} // namespace remora::campaign
