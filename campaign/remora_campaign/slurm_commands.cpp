#include "remora_campaign/slurm_commands.hpp"

#include "remora_campaign/subprocess.hpp"

#include <regex>
#include <sstream>
#include <stdexcept>

namespace remora::campaign {

namespace {

std::string trimmed(const std::string& text) {
    const auto first = text.find_first_not_of(" \t\r\n");
    if (first == std::string::npos) return "";
    return text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
}

std::string failure_text(const std::string& command, const ProgramOutput& output) {
    return command + " failed (exit code " + std::to_string(output.exit_code) +
           "): " + trimmed(output.err.empty() ? output.out : output.err);
}

// The value of KEY=VALUE in scontrol's one-line output; empty when absent.
std::string field(const std::string& text, const std::string& key) {
    const std::regex pattern("(^|\\s)" + key + "=(\\S*)");
    std::smatch match;
    return std::regex_search(text, match, pattern) ? match[2].str() : "";
}

// [D-]HH:MM:SS, or MM:SS for short runs.
double seconds_of(const std::string& duration) {
    double days = 0.0, total = 0.0;
    std::string clock = duration;
    if (const auto dash = clock.find('-'); dash != std::string::npos) {
        days = std::stod(clock.substr(0, dash));
        clock = clock.substr(dash + 1);
    }
    std::istringstream parts(clock);
    for (std::string part; std::getline(parts, part, ':');)
        total = total * 60.0 + std::stod(part);
    return days * 86400.0 + total;
}

} // namespace

std::string submit_batch_script(const std::filesystem::path& script) {
    const ProgramOutput output = run_program({"sbatch", "--parsable", script.string()});
    if (output.exit_code != 0)
        throw std::runtime_error(failure_text("sbatch " + script.string(), output));
    // "<job id>" or, on a federation, "<job id>;<cluster>".
    const std::string id = trimmed(output.out.substr(0, output.out.find(';')));
    if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
        throw std::runtime_error("sbatch " + script.string() + " printed no job id: " + output.out);
    return id;
}

std::map<std::string, QueuedTask> queued_tasks(const std::string& job_name) {
    const ProgramOutput output =
        run_program({"squeue", "-h", "-r", "--name", job_name, "-o", "%i %T %N"});
    if (output.exit_code != 0) throw std::runtime_error(failure_text("squeue", output));
    return parse_squeue(output.out);
}

std::optional<TaskRecord> task_record(const std::string& task_id) {
    const ProgramOutput output = run_program({"scontrol", "-o", "show", "job", task_id});
    if (output.exit_code != 0) return std::nullopt;
    return parse_scontrol_job(output.out);
}

std::map<std::string, QueuedTask> parse_squeue(const std::string& text) {
    std::map<std::string, QueuedTask> tasks;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
        std::istringstream words(line);
        std::string id;
        QueuedTask task;
        if (words >> id >> task.state) {
            words >> task.node;
            tasks[id] = task;
        }
    }
    return tasks;
}

std::optional<TaskRecord> parse_scontrol_job(const std::string& text) {
    TaskRecord record{field(text, "JobState"), field(text, "Reason"), field(text, "ExitCode"),
                      field(text, "BatchHost")};
    if (record.state.empty()) return std::nullopt;
    if (record.node == "(null)") record.node.clear();
    try {
        record.run_time_s = seconds_of(field(text, "RunTime"));
    } catch (const std::logic_error&) { // not a duration: unknown
    }
    return record;
}

} // namespace remora::campaign
