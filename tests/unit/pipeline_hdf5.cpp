#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "pipeline/Errors.hpp"
#include "pipeline/Hdf5File.hpp"
#include "pipeline/Provenance.hpp"

using namespace rockslide;

TEST(Hdf5File, RoundTripsDatasetsShapesAndAttributes) {
    const auto path = std::filesystem::temp_directory_path() / "rockslide_h5_test.h5";
    std::vector<double> xyz(3 * 5000);
    for (std::size_t i = 0; i < xyz.size(); ++i) xyz[i] = 0.5 * static_cast<double>(i) - 3.25;
    {
        Hdf5File f(path, Hdf5File::Mode::Create);
        f.write("particles/position", xyz, "m", "centres", {5000, 3});
        f.write("particles/part", std::vector<std::int32_t>{1, 2, 3}, "1", "parts");
        f.write("a/b/c/bytes", std::vector<std::uint8_t>{7, 8}, "1", "bytes");
        f.setAttribute("/", "origin_x", 123456.5);
        f.setAttribute("/", "epsg", std::int64_t{32648});
        f.setAttribute("particles/position", "unit", std::string("m"));
        Provenance p;
        p.stage = "source";
        p.stageKey = "abc";
        f.stampProvenance(p);
    }
    Hdf5File f(path, Hdf5File::Mode::ReadOnly);
    EXPECT_EQ(f.readDoubles("particles/position"), xyz);
    EXPECT_EQ(f.dims("particles/position"), (std::vector<std::uint64_t>{5000, 3}));
    EXPECT_EQ(f.readInts("particles/part"), (std::vector<std::int32_t>{1, 2, 3}));
    EXPECT_EQ(f.readBytes("a/b/c/bytes"), (std::vector<std::uint8_t>{7, 8}));
    EXPECT_DOUBLE_EQ(f.numberAttribute("/", "origin_x"), 123456.5);
    EXPECT_DOUBLE_EQ(f.numberAttribute("/", "epsg"), 32648.0);
    EXPECT_EQ(f.stringAttribute("particles/position", "unit"), "m");
    EXPECT_EQ(f.stringAttribute("/", "rockslide_stage"), "source");
    EXPECT_TRUE(f.exists("a/b/c"));
    EXPECT_FALSE(f.exists("a/x/c"));
    EXPECT_EQ(f.children("particles"), (std::vector<std::string>{"part", "position"}));
    EXPECT_THROW(f.readDoubles("nope"), IoError);
}

TEST(Hdf5File, ShapeMismatchAndBadFilesAreErrors) {
    const auto path = std::filesystem::temp_directory_path() / "rockslide_h5_test2.h5";
    Hdf5File f(path, Hdf5File::Mode::Create);
    EXPECT_THROW(f.write("x", std::vector<double>{1, 2, 3}, "m", "short", {2, 2}), IoError);
    const auto junk = std::filesystem::temp_directory_path() / "rockslide_not_h5.h5";
    std::ofstream(junk) << "not hdf5";
    EXPECT_THROW(Hdf5File(junk, Hdf5File::Mode::ReadOnly), IoError);
    EXPECT_THROW(Hdf5File("/nonexistent/x.h5", Hdf5File::Mode::ReadOnly), IoError);
}

TEST(Hdf5File, DatasetsCarryUnitsAndDescriptionAndNeedBoth) {
    const auto path = std::filesystem::temp_directory_path() / "rockslide_h5_test3.h5";
    {
        Hdf5File f(path, Hdf5File::Mode::Create);
        f.write("series/time", std::vector<double>{0.0, 0.1}, "s", "sample times");
        f.write("particles/position", std::vector<float>(6, 1.0f), "m", "centres, local frame", {2, 3});
        f.write("particles/part", std::vector<std::int32_t>{1, 2}, "1", "source part (1 = I)");
        EXPECT_THROW(f.write("bad/a", std::vector<double>{1.0}, "", "no units"), IoError);
        EXPECT_THROW(f.write("bad/b", std::vector<double>{1.0}, "m", ""), IoError);
        EXPECT_THROW(f.write("bad/c", std::vector<double>{1.0, 2.0, 3.0}, "m", "short", {2, 2}), IoError);
    }
    Hdf5File f(path, Hdf5File::Mode::ReadOnly);
    EXPECT_EQ(f.stringAttribute("series/time", "units"), "s");
    EXPECT_EQ(f.stringAttribute("series/time", "description"), "sample times");
    EXPECT_EQ(f.stringAttribute("particles/part", "units"), "1");
    EXPECT_EQ(f.dims("particles/position"), (std::vector<std::uint64_t>{2, 3}));
    // Refused writes leave no dataset behind.
    EXPECT_EQ(f.datasetPaths(), (std::vector<std::string>{"/particles/part", "/particles/position", "/series/time"}));
}

TEST(Hdf5File, ListsAttributesAndTellsTypes) {
    const auto path = std::filesystem::temp_directory_path() / "rockslide_h5_test4.h5";
    {
        Hdf5File f(path, Hdf5File::Mode::Create);
        f.write("d", std::vector<double>{1.0}, "m", "a length");
        f.write("f", std::vector<float>{1.0f}, "m", "a length");
        f.write("i", std::vector<std::int32_t>{1}, "1", "a count");
        f.write("l", std::vector<std::int64_t>{1}, "1", "a count");
        f.write("b", std::vector<std::uint8_t>{1}, "1", "a flag");
        f.setAttribute("/", "zeta", 1.0);
        f.setAttribute("/", "alpha", std::string("a"));
    }
    Hdf5File f(path, Hdf5File::Mode::ReadOnly);
    EXPECT_EQ(f.dataType("d"), "float64");
    EXPECT_EQ(f.dataType("f"), "float32");
    EXPECT_EQ(f.dataType("i"), "int32");
    EXPECT_EQ(f.dataType("l"), "int64");
    EXPECT_EQ(f.dataType("b"), "uint8");
    EXPECT_EQ(f.attributeNames("/"), (std::vector<std::string>{"alpha", "zeta"}));
    EXPECT_EQ(f.attributeNames("d"), (std::vector<std::string>{"description", "units"}));
}
