// Source packing on a synthetic inclined slab split into three parts.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "dem/source/PartIds.hpp"
#include "dem/source/SourcePacker.hpp"
#include "dem/Errors.hpp"

using namespace rockslide::dem;

namespace {

// A 600 m x 450 m slab, 30 m thick, on a plane dipping 32 deg towards -y; parts I/II/III are
// bands across x (scarps at x = 200 m and 400 m).
SourceGrid slab() {
    SourceGrid g;
    g.cols = 30;
    g.rows = 24;
    g.cellSize = 20.0;
    g.originX = 0.0;
    g.originY = 480.0;
    const std::size_t n = static_cast<std::size_t>(g.cols) * g.rows;
    g.bottom.resize(n);
    g.thickness.assign(n, 0.0);
    g.part.assign(n, 0);
    const double tanDip = std::tan(32.0 * std::numbers::pi / 180.0);
    for (int r = 0; r < g.rows; ++r)
        for (int c = 0; c < g.cols; ++c) {
            const double x = g.originX + (c + 0.5) * g.cellSize, y = g.originY - (r + 0.5) * g.cellSize;
            g.bottom[g.index(c, r)] = 1000.0 + y * tanDip;
            if (r >= 1 && r < 23) {
                g.thickness[g.index(c, r)] = 30.0;
                g.part[g.index(c, r)] = x < 200 ? 1 : (x < 400 ? 2 : 3);
            }
        }
    return g;
}

}  // namespace

TEST(SourcePacker, DensePackInsideVolumeWithBondsWithinParts) {
    const SourceGrid g = slab();
    PackingOptions o;
    o.count = 1500;
    o.monitors = {5, 6, 7};
    const auto t0 = std::chrono::steady_clock::now();
    const SourcePacking p = SourcePacker(o).pack(g);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(seconds, 20.0);
    ASSERT_EQ(p.position.size(), 1500u);
    EXPECT_NEAR(p.bulkVolume, 600.0 * 440.0 * 30.0, 1.0);
    // A jammed random pack between two walls only a few diameters apart: porosity well above
    // random close packing (0.36) but far below a loose cloud.
    EXPECT_GT(p.porosity, 0.36);
    EXPECT_LT(p.porosity, 0.55);
    EXPECT_GT(p.coordinationNumber, 3.0);
    double rMin = 1e300, rMax = 0;
    for (std::size_t i = 0; i < p.radius.size(); ++i) {
        rMin = std::min(rMin, p.radius[i]);
        rMax = std::max(rMax, p.radius[i]);
        const Vec3& x = p.position[i];
        const Vec3 nrm = g.bottomNormal(x.x(), x.y());
        EXPECT_GE((x.z() - g.bottomAt(x.x(), x.y())) * nrm.z(), p.radius[i] * (1 - 1e-9));
        EXPECT_GE((g.topAt(x.x(), x.y()) - x.z()) * nrm.z(), p.radius[i] * (1 - 1e-9));
    }
    // The final per-particle shrink (half the largest residual overlap) widens the requested
    // ratio a little.
    EXPECT_LE(rMax / rMin, 1.66 * 1.1);
    EXPECT_GT(rMax / rMin, 1.5);
    // No two spheres overlap.
    for (std::size_t i = 0; i < p.position.size(); ++i)
        for (std::size_t j = i + 1; j < p.position.size(); ++j)
            ASSERT_GE((p.position[i] - p.position[j]).norm(), p.radius[i] + p.radius[j] - 1e-9);
    // Parts from the polygons; bonds never across a scarp; there are neighbours across them.
    for (std::size_t i = 0; i < p.position.size(); ++i)
        EXPECT_EQ(p.part[i], p.position[i].x() < 200 ? 1 : (p.position[i].x() < 400 ? 2 : 3));
    EXPECT_GT(p.bonds.size(), 1500u);
    for (const auto& [a, b] : p.bonds) EXPECT_EQ(p.part[a], p.part[b]);
    EXPECT_GT(p.crossPartNeighbours, 0u);
    // Monitors: the requested count per part, near the top surface, numbered 1..18.
    int count[3] = {0, 0, 0};
    std::vector<int> seen(19, 0);
    for (std::size_t i = 0; i < p.position.size(); ++i) {
        if (!p.monitor[i]) continue;
        ++count[p.part[i] - 1];
        ++seen[p.monitor[i]];
        EXPECT_LE(g.topAt(p.position[i].x(), p.position[i].y()) - p.position[i].z(), 2.0 * p.radius[i] + 1e-9);
    }
    EXPECT_EQ(count[0], 5);
    EXPECT_EQ(count[1], 6);
    EXPECT_EQ(count[2], 7);
    for (int m = 1; m <= 18; ++m) EXPECT_EQ(seen[m], 1);
}

TEST(SourcePacker, RejectsAnEmptySource) {
    SourceGrid g = slab();
    std::fill(g.part.begin(), g.part.end(), 0);
    EXPECT_THROW(SourcePacker(PackingOptions{}).pack(g), rockslide::dem::ParameterError);
}

TEST(SourcePacker, RejectsPartIdsWithAGap) {
    // Parts 1 and 3 (the slab's middle band renumbered): part 2 has no cell, and the grid says so.
    SourceGrid g = slab();
    for (auto& p : g.part)
        if (p == 2) p = 1;
    try {
        g.check();
        FAIL() << "a grid with parts 1 and 3 was accepted";
    } catch (const rockslide::dem::ParameterError& e) {
        EXPECT_NE(std::string(e.what()).find("part 2 has no cell"), std::string::npos) << e.what();
    }
    // The rule itself: the largest id, and the first of 1..P that no entry holds; 0 is outside.
    using rockslide::dem::scanPartIds;
    EXPECT_EQ(scanPartIds(std::vector<std::int32_t>{}).parts, 0);
    EXPECT_EQ(scanPartIds(std::vector<std::int32_t>{0, 2, 1, 0}).parts, 2);
    EXPECT_EQ(scanPartIds(std::vector<std::int32_t>{0, 2, 1, 0}).missing, 0);
    EXPECT_EQ(scanPartIds(std::vector<std::int32_t>{4, 1, 0, 2}).missing, 3);
}

namespace {

// A 100 m x 60 m block, 12 m thick, on a plane dipping 30 deg towards -y: one part.
SourceGrid block() {
    SourceGrid g;
    g.cols = 14;
    g.rows = 10;
    g.cellSize = 10.0;
    g.originX = 0.0;
    g.originY = 100.0;
    const std::size_t n = static_cast<std::size_t>(g.cols) * g.rows;
    g.bottom.resize(n);
    g.thickness.assign(n, 0.0);
    g.part.assign(n, 0);
    const double tanDip = std::tan(30.0 * std::numbers::pi / 180.0);
    for (int r = 0; r < g.rows; ++r)
        for (int c = 0; c < g.cols; ++c) {
            g.bottom[g.index(c, r)] = 500.0 + (g.originY - (r + 0.5) * g.cellSize) * tanDip;
            if (c >= 2 && c < 12 && r >= 2 && r < 8) {
                g.thickness[g.index(c, r)] = 12.0;
                g.part[g.index(c, r)] = 1;
            }
        }
    return g;
}

long suggestedCount(const std::string& fix) {
    const auto at = fix.find("use at least ");
    if (at == std::string::npos) return -1;
    return std::stol(fix.substr(at + 13));
}

}  // namespace

// Too few particles for the volume: the spheres would grow thicker than the block and the pack's
// porosity come out negative (as 200 particles on Wenjiagou did: -6.4). Refused before packing,
// naming particle_count and a count that does pack.
TEST(SourcePacker, RefusesACountThatCannotFillTheSource) {
    const SourceGrid g = block();
    PackingOptions o;
    o.count = 20;
    const FillCheck f = SourcePacker(o).fillCheck(g);
    EXPECT_FALSE(f.fits);
    EXPECT_DOUBLE_EQ(f.medianThickness, 12.0);
    EXPECT_GT(f.largestDiameter, SourcePacker::kMaxDiameterToThickness * 12.0);
    long suggested = -1;
    try {
        SourcePacker(o).pack(g);
        ADD_FAILURE() << "20 particles in a 12 m thick block were packed";
    } catch (const ParameterError& e) {
        EXPECT_EQ(e.field(), "particle_count");
        EXPECT_NE(e.message().find("cannot fill the source"), std::string::npos) << e.message();
        suggested = suggestedCount(e.fix());
    }
    ASSERT_GT(suggested, 20);
    EXPECT_EQ(suggested, f.suggestedCount);
    o.count = static_cast<int>(suggested);
    EXPECT_TRUE(SourcePacker(o).fillCheck(g).fits);
    const SourcePacking p = SourcePacker(o).pack(g);
    EXPECT_GE(p.porosity, 0.25);
    EXPECT_LE(p.porosity, 0.65);
}

// The check after packing: a porosity outside [minPorosity, maxPorosity] is refused (here a
// sound pack against a range that excludes it; the fill check alone lets it through).
TEST(SourcePacker, RefusesAPorosityOutsideTheRangeAfterPacking) {
    const SourceGrid g = block();
    PackingOptions o;
    o.count = 150;
    const SourcePacking p = SourcePacker(o).pack(g);
    ASSERT_GT(p.porosity, 0.3);
    o.minPorosity = p.porosity + 0.01;
    try {
        SourcePacker(o).pack(g);
        ADD_FAILURE() << "a porosity of " << p.porosity << " below the minimum was accepted";
    } catch (const ParameterError& e) {
        EXPECT_EQ(e.field(), "particle_count");
        EXPECT_NE(e.message().find("porosity"), std::string::npos) << e.message();
        EXPECT_GT(suggestedCount(e.fix()), 150);
    }
    o.minPorosity = 0.25;
    o.maxPorosity = p.porosity - 0.01;
    EXPECT_THROW(SourcePacker(o).pack(g), ParameterError);
}

// 150 particles in the 12 m block (300 in the 30 m slab were too few to fill it: the fill check
// refuses them).
TEST(SourcePacker, DeterministicForSeedAndThreads) {
    const SourceGrid g = block();
    PackingOptions o;
    o.count = 150;
    o.monitors = {3};
    const SourcePacking a = SourcePacker(o).pack(g);
    o.threads = 2;
    const SourcePacking b = SourcePacker(o).pack(g);
    ASSERT_EQ(a.position.size(), b.position.size());
    for (std::size_t i = 0; i < a.position.size(); ++i) ASSERT_EQ(a.position[i], b.position[i]);
    EXPECT_EQ(a.bonds, b.bonds);
    o.seed = 7;
    const SourcePacking c = SourcePacker(o).pack(g);
    EXPECT_NE(a.position[0], c.position[0]);
}


// Any number of parts: the block as one part, and split into four bands across x. Counts,
// monitors and bonds per part; a gap in the ids and a monitor list of the wrong length are
// refused.
TEST(SourcePacker, OnePartAndFourParts) {
    SourceGrid g = block();
    PackingOptions o;
    o.count = 150;
    o.monitors = {4};
    const SourcePacking one = SourcePacker(o).pack(g);
    ASSERT_EQ(one.partCount, (std::vector<int>{150}));
    EXPECT_EQ(std::count_if(one.monitor.begin(), one.monitor.end(), [](int m) { return m > 0; }), 4);

    for (std::size_t k = 0; k < g.part.size(); ++k)
        if (g.part[k] > 0) g.part[k] = 1 + static_cast<int>(k % g.cols - 2) * 4 / 10;  // cols 2..11 -> 1..4
    ASSERT_EQ(g.partCount(), 4);
    o.monitors = {1, 2, 3, 4};
    const SourcePacking four = SourcePacker(o).pack(g);
    ASSERT_EQ(four.partCount.size(), 4u);
    int total = 0;
    std::vector<int> counted(4, 0), monitors(4, 0);
    for (std::size_t i = 0; i < four.part.size(); ++i) {
        ASSERT_GE(four.part[i], 1);
        ASSERT_LE(four.part[i], 4);
        EXPECT_EQ(four.part[i], g.partAt(four.position[i].x(), four.position[i].y()));
        ++counted[four.part[i] - 1];
        if (four.monitor[i] > 0) ++monitors[four.part[i] - 1];
    }
    for (int p = 0; p < 4; ++p) {
        EXPECT_GT(four.partCount[p], 10) << p;
        total += four.partCount[p];
    }
    EXPECT_EQ(total, 150);
    EXPECT_EQ(counted, four.partCount);
    EXPECT_EQ(monitors, (std::vector<int>{1, 2, 3, 4}));
    for (const auto& [a, b] : four.bonds) EXPECT_EQ(four.part[a], four.part[b]);
    EXPECT_GT(four.crossPartNeighbours, 0u);

    o.monitors = {1, 2, 3};
    EXPECT_THROW(SourcePacker(o).pack(g), ParameterError);
    for (auto& p : g.part)
        if (p == 2) p = 1;  // ids 1, 3, 4: part 2 missing
    o.monitors = {};
    try {
        SourcePacker(o).pack(g);
        ADD_FAILURE() << "part ids with a gap were packed";
    } catch (const ParameterError& e) {
        EXPECT_EQ(e.field(), "source_grid");
        EXPECT_NE(e.message().find("part 2 has no cell"), std::string::npos) << e.message();
    }
}
