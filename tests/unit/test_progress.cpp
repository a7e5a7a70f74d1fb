// Progress lines (issue 18, defect 11): the preparations before the first step (the glass, the
// clump) report as the step loop does, each line led by its label and giving the steps done
// and their bound; disabled (--quiet) nothing is printed.
#include "remora/io/progress.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace {

using remora::ProgressReporter;
using remora::ProgressSettings;

// What the reporter wrote into its stream.
std::string text_of(std::FILE* stream) {
    std::fflush(stream);
    std::rewind(stream);
    std::string text;
    for (int c = std::fgetc(stream); c != EOF; c = std::fgetc(stream))
        text += static_cast<char>(c);
    return text;
}

// A line at every update: no quiet start, no interval.
ProgressSettings immediate(std::FILE* stream) {
    ProgressSettings settings;
    settings.quiet_start_s = 0.0;
    settings.interval_s = 0.0;
    settings.stream = stream;
    return settings;
}

TEST(Progress, GlassLinesGiveTheLabelTheStepsAndTheirBound) {
    std::FILE* stream = std::tmpfile();
    ASSERT_NE(stream, nullptr);
    ProgressSettings settings = immediate(stream);
    settings.label = "glass: relaxation";
    settings.max_steps = 40;
    ProgressReporter progress(settings);
    progress.update(12, "density scatter 0.034 (target 0.01)");
    progress.finish(13);
    const std::string text = text_of(stream);
    std::fclose(stream);
    EXPECT_NE(text.find("glass: relaxation step 12/40  density scatter 0.034 (target 0.01)"),
              std::string::npos)
        << text;
    // The bound on the steps bounds the time: the glass may stop on its tolerance earlier.
    EXPECT_NE(text.find("at most"), std::string::npos) << text;
    EXPECT_NE(text.find("glass: relaxation done: 13 steps"), std::string::npos) << text;
}

TEST(Progress, ClumpLinesGiveTheLabelAndTheTimeAgainstItsEnd) {
    std::FILE* stream = std::tmpfile();
    ASSERT_NE(stream, nullptr);
    ProgressSettings settings = immediate(stream);
    settings.label = "clump: relaxation";
    settings.t_end = 2.0;
    settings.time_unit = " Gyr";
    ProgressReporter progress(settings);
    progress.update(30, 0.5, 0.01);
    progress.finish(120, 2.0);
    const std::string text = text_of(stream);
    std::fclose(stream);
    EXPECT_NE(text.find("clump: relaxation step 30  t = 0.5 Gyr  dt = 0.01 Gyr  25%"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("clump: relaxation done: 120 steps to t = 2 Gyr"), std::string::npos)
        << text;
}

// The step loop's lines keep their form: no label.
TEST(Progress, StepLoopLinesHaveNoLabel) {
    std::FILE* stream = std::tmpfile();
    ASSERT_NE(stream, nullptr);
    ProgressSettings settings = immediate(stream);
    settings.t_end = 1.0;
    ProgressReporter progress(settings);
    progress.update(7, 0.5, 0.1);
    const std::string text = text_of(stream);
    std::fclose(stream);
    EXPECT_EQ(text.rfind("step 7  t = 0.5  dt = 0.1  50%", 0), 0u) << text;
}

TEST(Progress, DisabledPrintsNothing) {
    std::FILE* stream = std::tmpfile();
    ASSERT_NE(stream, nullptr);
    ProgressSettings settings = immediate(stream);
    settings.enabled = false;
    settings.label = "glass: relaxation";
    settings.max_steps = 40;
    ProgressReporter progress(settings);
    progress.update(12, "density scatter 0.034 (target 0.01)");
    progress.update(13, 1.0, 0.1);
    progress.finish(13);
    progress.finish(13, 1.0);
    EXPECT_EQ(text_of(stream), "");
    std::fclose(stream);
}

// Work shorter than the quiet start (3 s by default) prints nothing, not even its closing line.
TEST(Progress, ShortWorkPrintsNothing) {
    std::FILE* stream = std::tmpfile();
    ASSERT_NE(stream, nullptr);
    ProgressSettings settings;
    settings.stream = stream;
    settings.max_steps = 40;
    ProgressReporter progress(settings);
    progress.update(1, "density scatter 0.3 (target 0.01)");
    progress.finish(1);
    EXPECT_EQ(text_of(stream), "");
    std::fclose(stream);
}

} // namespace
