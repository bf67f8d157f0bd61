// A run's series checkpoint: every array and the release state come back as saved, and a
// truncated file is an error naming it (not a silently shorter series).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "pipeline/AtomicFile.hpp"
#include "run/RunSeries.hpp"

using namespace rockslide;
namespace fs = std::filesystem;

TEST(RunSeries, SaveLoadRoundTripAndTruncation) {
    RunSeries s;
    double x = 0.25;
    for (std::vector<double>* v : s.arrays()) {
        for (int k = 0; k < 5; ++k) v->push_back(x += 1.5);
        x *= -1.0;
    }
    s.released = {true, false, true};
    s.peakKinetic = 123.456;
    const fs::path file = fs::temp_directory_path() / "rockslide_run_series.bin";
    s.save(file);
    RunSeries back;
    back.load(file);
    const auto a = s.arrays();
    const auto b = back.arrays();
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(*a[k], *b[k]) << "array " << k;
    EXPECT_EQ(back.released, s.released);
    EXPECT_EQ(back.peakKinetic, s.peakKinetic);

    // A run of another part count (the source changed) does not take the checkpoint.
    try {
        RunSeries other;
        other.released.assign(2, false);
        other.load(file);
        FAIL() << "a checkpoint of 3 parts was loaded into a run of 2";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("holds 3 source part(s), the run 2"), std::string::npos) << e.what();
    }

    const std::string bytes = readFile(file);
    writeFileAtomic(file, bytes.substr(0, bytes.size() - 3));
    try {
        RunSeries c;
        c.load(file);
        FAIL() << "a truncated series checkpoint was accepted";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
    fs::remove(file);
}
