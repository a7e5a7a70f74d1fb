// A job is its scene and the bytes of the files it reads: a scene whose initial conditions
// come from a file gets a new job id when the file is edited in place, its old id back when the
// file is restored, and a clear error when the file is missing.
#include "remora/spec/schema.hpp"
#include "remora_campaign/campaign_spec.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace remora::campaign {
namespace {

namespace fs = std::filesystem;

class InputFiles : public ::testing::Test {
protected:
    void SetUp() override {
        directory = fs::temp_directory_path() / ("remora_input_files_" + std::to_string(getpid()));
        fs::remove_all(directory);
        fs::create_directories(directory);
        std::ofstream(directory / "scene.json") << R"({
  "name": "from_file",
  "box": {"size": [1, 1, 1], "periodic": true},
  "integrator": {"max_steps": 1},
  "initial_conditions": {"type": "file", "file": "ics.hdf5"}
})";
        std::ofstream(directory / "campaign.json") << R"({
  "name": "from_file",
  "base_scene": "scene.json",
  "axes": [{"name": "courant", "path": "/integrator/courant", "values": [0.2, 0.3]}]
})";
        write_input("first contents");
    }
    void TearDown() override { fs::remove_all(directory); }

    void write_input(const std::string& bytes) const {
        std::ofstream(directory / "ics.hdf5", std::ios::binary) << bytes;
    }
    std::vector<std::string> ids() const {
        std::vector<std::string> found;
        for (const Job& job : expand_jobs(load_campaign(directory / "campaign.json")))
            found.push_back(job.id);
        return found;
    }

    fs::path directory;
};

TEST_F(InputFiles, EditingTheFileMakesNewJobsAndRestoringItTheOldOnes) {
    const auto first = ids();
    ASSERT_EQ(first.size(), 2u);
    EXPECT_NE(first[0], first[1]);
    write_input("edited contents");
    const auto edited = ids();
    EXPECT_NE(edited[0], first[0]);
    EXPECT_NE(edited[1], first[1]);
    write_input("first contents");
    EXPECT_EQ(ids(), first);
}

TEST_F(InputFiles, AMissingFileIsASpecErrorNamingItsField) {
    fs::remove(directory / "ics.hdf5");
    try {
        ids();
        FAIL() << "expected a SpecError";
    } catch (const SpecError& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("/initial_conditions/file"), std::string::npos) << message;
        EXPECT_NE(message.find("no such file"), std::string::npos) << message;
    }
}

} // namespace
} // namespace remora::campaign
