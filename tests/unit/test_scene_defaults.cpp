// The schema's "default" keywords document the defaults that scene.hpp's member initialisers
// set (issue 19): every schema default must be what the writer emits for a default-constructed
// section, and every key the writer emits must be a property of the schema.
#include "remora/spec/scene.hpp"
#include "remora/spec/schema.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace {

using nlohmann::json;
using remora::Scene;

struct SchemaDefault {
    std::string pointer; // into the scene document
    std::string branch;  // the "type" of the innermost oneOf alternative, "" outside any
    json value;
};

// Walks the schema as a scene document nests: properties are keys, items are array elements
// (all at index 0), $ref is followed and each oneOf/anyOf/allOf alternative is walked in turn.
class SchemaWalk {
public:
    explicit SchemaWalk(json schema) : root_(std::move(schema)) { walk(root_, "", ""); }

    const std::vector<SchemaDefault>& defaults() const { return defaults_; }
    const std::set<std::string>& properties() const { return properties_; }

private:
    void walk(const json& node, const std::string& pointer, const std::string& branch) {
        if (node.contains("default")) defaults_.push_back({pointer, branch, node.at("default")});
        if (node.contains("$ref")) walk(resolve(node), pointer, branch);
        for (const char* keyword : {"oneOf", "anyOf", "allOf"})
            if (node.contains(keyword))
                for (const json& alternative : node.at(keyword))
                    walk(alternative, pointer, branch_of(alternative, branch));
        if (node.contains("properties")) {
            for (const auto& [key, child] : node.at("properties").items()) {
                properties_.insert(pointer + "/" + key);
                walk(child, pointer + "/" + key, branch);
            }
        }
        if (node.contains("items") && node.at("items").is_object())
            walk(node.at("items"), pointer + "/0", branch);
    }

    const json& resolve(const json& node) const {
        const std::string reference = node.at("$ref").get<std::string>();
        return root_.at(json::json_pointer(reference.substr(1))); // "#/definitions/..."
    }

    // A variant's alternative names itself by a constant "type".
    std::string branch_of(const json& alternative, const std::string& enclosing) const {
        const json& resolved = alternative.contains("$ref") ? resolve(alternative) : alternative;
        const auto type = json::json_pointer("/properties/type/const");
        return resolved.contains(type) ? resolved.at(type).get<std::string>() : enclosing;
    }

    json root_;
    std::vector<SchemaDefault> defaults_;
    std::set<std::string> properties_;
};

const SchemaWalk& scene_schema() {
    static const SchemaWalk walk(json::parse(remora::embedded_schema("scene")));
    return walk;
}

// A default scene with every optional member set, so that the writer emits every key.
Scene scene_with(remora::InitialConditions initial_conditions) {
    Scene scene;
    scene.description = "every key";
    scene.integrator.t_end = 1.0;
    scene.integrator.max_steps = 1;
    scene.shock_tube = remora::ShockTubeConfig{};
    scene.initial_conditions = std::move(initial_conditions);
    return scene;
}

// Default regions at /initial_conditions/regions/0; the second region has the other shape and
// velocity, for the keys only.
json regions_scene() {
    remora::RegionsInitialConditions regions;
    remora::Region region;
    region.pressure = 1.0;
    region.internal_energy = 1.0;
    regions.regions.push_back(region);
    region.shape = remora::SphereShape{};
    region.velocity = remora::RadialVelocity{};
    regions.regions.push_back(region);
    regions.point_energy = remora::PointEnergy{};
    return scene_with(regions);
}

json drag_scene() {
    remora::DragInitialConditions drag;
    drag.medium.file = "medium.hdf5";
    drag.clump.file = "clump.hdf5";
    return scene_with(drag);
}

json file_scene() {
    return scene_with(remora::FileInitialConditions{"particles.hdf5"});
}

// The written scene each schema default is compared with, by the branch it lies in.
const std::map<std::string, json>& written_by_branch() {
    static const std::map<std::string, json> written = {
        {"", regions_scene()}, {"regions", regions_scene()}, {"drag", drag_scene()}};
    return written;
}

// Every key of a written document as a pointer, array elements of objects at index 0 as in
// SchemaWalk.
void collect_keys(const json& value, const std::string& pointer, std::set<std::string>& keys) {
    if (value.is_object()) {
        for (const auto& [key, child] : value.items()) {
            keys.insert(pointer + "/" + key);
            collect_keys(child, pointer + "/" + key, keys);
        }
    }
    if (value.is_array())
        for (const json& element : value)
            if (element.is_object()) collect_keys(element, pointer + "/0", keys);
}

TEST(SceneDefaults, EverySchemaDefaultIsTheStructDefault) {
    const std::vector<SchemaDefault>& defaults = scene_schema().defaults();
    // The walk reaches every section, so a broken walk cannot pass by finding nothing.
    EXPECT_GT(defaults.size(), 60u);
    for (const SchemaDefault& expected : defaults) {
        const auto written = written_by_branch().find(expected.branch);
        if (written == written_by_branch().end()) {
            ADD_FAILURE() << expected.pointer << ": a default in the \"" << expected.branch
                          << "\" alternative, which this test has no written scene for";
            continue;
        }
        const json::json_pointer pointer(expected.pointer);
        if (!written->second.contains(pointer)) {
            ADD_FAILURE() << expected.pointer << ": schema default " << expected.value.dump()
                          << ", but the writer emits no such field";
            continue;
        }
        EXPECT_EQ(written->second.at(pointer), expected.value)
            << expected.pointer << ": schema default " << expected.value.dump()
            << ", struct default " << written->second.at(pointer).dump();
    }
}

TEST(SceneDefaults, EveryWrittenKeyIsASchemaProperty) {
    std::set<std::string> keys;
    for (const json& written : {regions_scene(), drag_scene(), file_scene()})
        collect_keys(written, "", keys);
    for (const std::string& key : keys)
        EXPECT_TRUE(scene_schema().properties().count(key))
            << key << " is written but is not a property of the scene schema";
}

// The reader and the writer walk one field list: what is written reads back to itself.
TEST(SceneDefaults, WrittenSceneReadsBackUnchanged) {
    for (const json& written : {regions_scene(), drag_scene(), file_scene()})
        EXPECT_EQ(json(written.get<Scene>()), written);
}

} // namespace
