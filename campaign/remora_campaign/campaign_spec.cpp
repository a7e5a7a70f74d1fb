#include "remora_campaign/campaign_spec.hpp"

#include "remora/spec/scene_file.hpp"
#include "remora/spec/schema.hpp"
#include "remora_campaign/canonical.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>

namespace remora::campaign {

namespace fs = std::filesystem;

namespace {

// The scene a grid point describes, resolved exactly as `solver run` would resolve it.
nlohmann::json resolve_scene(const nlohmann::json& scene, const std::string& source) {
    require_valid_scene(scene, source);
    Scene resolved = scene.get<Scene>();
    check_scene(resolved, source);
    return nlohmann::json(resolved);
}

// The input files a scene reads (a file-based scene's, a drag scene's medium and clump), by
// JSON pointer.
std::vector<nlohmann::json::json_pointer> input_file_fields(const nlohmann::json& scene) {
    std::vector<nlohmann::json::json_pointer> fields;
    for (const char* pointer : {"/initial_conditions/file", "/initial_conditions/medium/file",
                                "/initial_conditions/clump/file"})
        if (scene.contains(nlohmann::json::json_pointer(pointer))) fields.emplace_back(pointer);
    return fields;
}

// A job is its scene and what its input files hold (the model of Snakemake's rerun on changed
// inputs): the id of a scene that reads files also hashes their bytes, so that a file edited
// in place makes a new job. Scenes without files keep the id of their scene alone. Each file is
// hashed once per expansion (digests, by path), however many grid points read it.
std::string identify(const nlohmann::json& scene, const std::string& source,
                     std::map<std::string, std::string>& digests) {
    const auto fields = input_file_fields(scene);
    if (fields.empty()) return job_id(scene);
    nlohmann::json contents = nlohmann::json::object();
    for (const auto& field : fields) {
        const std::string file = scene.at(field).get<std::string>();
        if (const auto known = digests.find(file); known != digests.end()) {
            contents[file] = known->second;
            continue;
        }
        if (!fs::is_regular_file(file))
            throw SpecError(source + ": at " + field.to_string() + ": " + file + ": no such file");
        std::ifstream stream(file, std::ios::binary);
        const std::string bytes{std::istreambuf_iterator<char>(stream),
                                std::istreambuf_iterator<char>()};
        if (stream.bad())
            throw SpecError(source + ": at " + field.to_string() + ": cannot read " + file);
        contents[file] = digests[file] = sha256_hex(bytes);
    }
    return job_id({{"scene", scene}, {"input_files", contents}});
}

// The paths a spec writes relative to its own file, as JSON pointers.
const std::vector<nlohmann::json::json_pointer>& relative_path_fields() {
    static const std::vector<nlohmann::json::json_pointer> fields = {
        nlohmann::json::json_pointer("/base_scene"), nlohmann::json::json_pointer("/presets"),
        nlohmann::json::json_pointer("/table/paper")};
    return fields;
}

// A spec that extends another is the other with its own fields in place of the other's and
// the two sets of overrides merged, its own last: the same study under one more setting, as
// other jobs. Inherited paths are made absolute, so that each stays relative to the file that
// wrote it.
nlohmann::json extended_document(const fs::path& file, nlohmann::json document, int depth) {
    require_valid(document, "campaign", file.string());
    if (!document.contains("extends")) return document;
    if (depth >= 8)
        throw SpecError(file.string() + ": at /extends: more than 8 specs deep (a cycle?)");
    const fs::path base_file =
        fs::absolute(file).parent_path() / document.at("extends").get<std::string>();
    nlohmann::json base = extended_document(
        base_file, read_json_file(base_file, "campaign (extended by " + file.string() + ")"),
        depth + 1);
    for (const auto& field : relative_path_fields())
        if (base.contains(field))
            base[field] =
                (fs::absolute(base_file).parent_path() / base.at(field).get<std::string>())
                    .lexically_normal()
                    .string();
    nlohmann::json overrides = base.value("overrides", nlohmann::json::object());
    overrides.update(document.value("overrides", nlohmann::json::object()));
    document.erase("extends");
    base.update(document);
    if (!overrides.empty()) base["overrides"] = overrides;
    require_valid(base, "campaign", file.string() + " (extending " + base_file.string() + ")");
    return base;
}

// slurm_only's axes and values, each of which must be the grid's: a misspelt one would quietly
// run a costly cell on the workstation.
std::map<std::string, std::vector<nlohmann::json>> slurm_only_points(const CampaignSpec& spec,
                                                                     const nlohmann::json& field) {
    std::map<std::string, std::vector<nlohmann::json>> points;
    for (const auto& item : field.items()) {
        // Not a structured binding: Clang 14 cannot capture one in the lambda below.
        const std::string name = item.key();
        const nlohmann::json& values = item.value();
        const auto axis = std::find_if(spec.axes.begin(), spec.axes.end(),
                                       [&](const Axis& a) { return a.name == name; });
        const std::string where = spec.file.string() + ": at /slurm_only/" + name + ": ";
        if (axis == spec.axes.end()) throw SpecError(where + "the grid has no such axis");
        for (const auto& value : values)
            if (std::find(axis->values.begin(), axis->values.end(), value) == axis->values.end())
                throw SpecError(where + "the axis has no value " + value.dump());
        points[name] = values.get<std::vector<nlohmann::json>>();
    }
    return points;
}

} // namespace

bool is_slurm_only(const CampaignSpec& spec, const Job& job) {
    if (spec.slurm_only.empty()) return false;
    for (const auto& [name, values] : spec.slurm_only)
        if (std::find(values.begin(), values.end(), job.coordinates.at(name)) == values.end())
            return false;
    return true;
}

fs::path find_campaign_file(const std::string& name) {
    const fs::path given(name);
    if (fs::exists(given) || given.has_parent_path()) return given;
    return fs::path(REMORA_CAMPAIGN_SPECS_DIR) / given;
}

CampaignSpec load_campaign(const fs::path& file) {
    CampaignSpec spec;
    spec.file = file;
    spec.document = read_json_file(file, "campaign");
    const nlohmann::json document = extended_document(file, spec.document, 0);
    spec.name = document.at("name");
    spec.zip = document.value("zip", false);
    spec.jobs = document.value("jobs", 2);
    spec.timeout_s = document.value("timeout_s", 7200.0);
    if (document.contains("memory_limit_mb"))
        spec.memory_limit_mb = document.at("memory_limit_mb").get<long long>();
    spec.slurm = slurm_resources_from(document);
    if (spec.slurm.time.empty()) spec.slurm.time = slurm_time_limit(spec.timeout_s);
    const fs::path directory = fs::absolute(file).parent_path();
    spec.presets = load_presets(document.contains("presets")
                                    ? directory / document.at("presets").get<std::string>()
                                    : default_presets_file());
    const fs::path base_file = directory / document.at("base_scene").get<std::string>();
    nlohmann::json base = nlohmann::json(load_scene(base_file));
    if (document.contains("overrides"))
        for (const auto& [pointer, value] : document.at("overrides").items()) {
            // Found by fuzz/campaign_spec_fuzzer: a key that is not a JSON pointer (no leading
            // '/', or a '~' not followed by 0 or 1) threw past every error handler.
            nlohmann::json::json_pointer where;
            try {
                where = nlohmann::json::json_pointer(pointer);
            } catch (const nlohmann::json::parse_error& error) {
                throw SpecError(file.string() + ": at /overrides: \"" + pointer +
                                "\" is not a JSON pointer (" + error.what() + ")");
            }
            if (!base.contains(where))
                throw SpecError(file.string() + ": at /overrides: " + pointer +
                                " is not a field of the scene");
            base[where] = value;
        }
    spec.base_scene = resolve_scene(base, file.string() + " (base scene with overrides)");
    for (const auto& axis : document.at("axes"))
        spec.axes.push_back({axis.at("name"), axis.at("path"),
                             axis.at("values").get<std::vector<nlohmann::json>>()});
    if (document.contains("slurm_only"))
        spec.slurm_only = slurm_only_points(spec, document.at("slurm_only"));
    if (document.contains("table")) {
        TableSpec table;
        table.paper = directory / document.at("table").at("paper").get<std::string>();
        for (const auto& [column, row] : document.at("table").at("rows").items()) {
            TableRowAxis axis{row.at("axis"), {}};
            if (row.contains("values"))
                for (const auto& [paper_value, axis_value] : row.at("values").items())
                    axis.values[paper_value] = axis_value;
            table.rows[column] = axis;
        }
        spec.table = table;
    }
    return spec;
}

std::vector<Job> expand_jobs(const CampaignSpec& spec) {
    std::vector<GridPoint> points;
    try {
        points = expand(spec.presets, spec.base_scene, spec.axes, spec.zip);
    } catch (const std::invalid_argument& error) {
        throw SpecError(spec.file.string() + ": at /axes: " + error.what());
    }
    std::map<std::string, std::string> digests;
    std::vector<Job> jobs;
    for (const GridPoint& point : points) {
        const std::string source =
            spec.file.string() + " (grid point " + point.coordinates.dump() + ")";
        nlohmann::json scene = resolve_scene(point.scene, source);
        jobs.push_back({identify(scene, source, digests), point.coordinates, std::move(scene)});
    }
    return jobs;
}

} // namespace remora::campaign
