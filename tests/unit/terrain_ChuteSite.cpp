// The tiny chute test site: measured on its rasters.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/Errors.hpp"
#include "terrain/ChuteSite.hpp"
#include "terrain/TerrainAnalysis.hpp"
#include "terrain/TinMesher.hpp"

using namespace rockslide;

TEST(TerrainChuteSite, ChuteSourceAndRunout) {
    SiteData s = ChuteSite().generate();
    EXPECT_EQ(s.dem.cols(), 80);
    EXPECT_EQ(s.dem.rows(), 30);
    PlaneFit fit = fitPlane(s.dem, s.parts);
    EXPECT_NEAR(fit.dipDeg, 33.0, 0.1);
    EXPECT_NEAR(fit.dipAzimuthDeg, 270.0, 0.1);
    double area[4] = {0, 0, 0, 0}, volume = 0;
    for (std::size_t i = 0; i < s.parts.data().size(); ++i) {
        int part = int(s.parts.data()[i]);
        area[part] += 100.0;
        if (part) volume += 100.0 * s.thickness.data()[i];
        if (part) EXPECT_NEAR(s.thickness.data()[i] * std::cos(fit.dipDeg * M_PI / 180), 12.0, 1e-9);
    }
    EXPECT_NEAR(area[1], area[2], 1e-9);
    EXPECT_NEAR(area[2], area[3], 1e-9);
    EXPECT_GT(volume, 40e3);  // a few hundred particles of a few metres
    EXPECT_LT(volume, 150e3);
    // Part I is the front (west, downslope).
    double x1 = 0, x3 = 0;
    for (int r = 0; r < s.dem.rows(); ++r)
        for (int c = 0; c < s.dem.cols(); ++c) {
            if (s.parts.at(c, r) == 1) x1 += s.dem.cellCenterX(c);
            if (s.parts.at(c, r) == 3) x3 += s.dem.cellCenterX(c);
        }
    EXPECT_LT(x1, x3);
    // The floor is gentle (< 2 deg) and the path ends on it.
    Raster slope = slopeDegrees(s.dem);
    EXPECT_LT(slope.sample(s.path.back()[0], s.path.back()[1]), 2.0);
    EXPECT_EQ(s.profiles.size(), 6u);
    EXPECT_EQ(s.sourceParts.size(), 3u);
    TinOptions opt;
    opt.targetTriangles = 500;
    TinResult tin = meshDemGreedy(s.dem, opt);
    EXPECT_LT(tin.maxErrorM, 1e-3);  // planes: exact with few triangles
}

TEST(TerrainChuteSite, SitePathFieldToeDefaultsToTheLastVertexAndBadInputNamesTheKey) {
    SiteData s = ChuteSite().generate();
    // site.json as writeSite lays it out: the chute's path ends at its field toe.
    nlohmann::json j = {{"path", nlohmann::json::array()}};
    for (const auto& q : s.path) j["path"].push_back({q[0], q[1]});
    SitePath p = sitePathFromJson(j, "site.json");
    ASSERT_EQ(p.points.size(), s.path.size());
    EXPECT_EQ(p.fieldToeVertex, s.path.size() - 1);
    EXPECT_NEAR(p.fieldToeChainage(), Polyline(s.path).length(), 1e-9);
    EXPECT_NEAR(measureSiteBasics(s)["path_length_m"].get<double>(), Polyline(s.path).length(), 1e-9);
    // A field toe before the end: the chainage and the thalweg stop there.
    j["field_toe"] = {{"vertex", 1}};
    p = sitePathFromJson(j, "site.json");
    EXPECT_EQ(p.toFieldToe().size(), 2u);
    EXPECT_NEAR(p.fieldToeChainage(), std::hypot(s.path[1][0] - s.path[0][0], s.path[1][1] - s.path[0][1]), 1e-9);
    // Bad input: an IoError naming the file and the key.
    j["field_toe"] = {{"vertex", 7}};
    try {
        sitePathFromJson(j, "site.json");
        FAIL() << "accepted a field toe past the path";
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("field_toe"), std::string::npos) << e.what();
        EXPECT_EQ(e.file(), "site.json");
    }
    j.erase("field_toe");
    j["path"][1] = "x";
    EXPECT_THROW(sitePathFromJson(j, "site.json"), IoError);
}
