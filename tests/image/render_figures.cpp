// Image-diff tests: every figure type rendered from the synthetic chute and compared with the
// baselines in tests/image/baselines/ (alternates name_1.png, ... accepted). On failure the
// test image and a diff image are written to <build>/image-test-output/. A missing baseline
// fails and writes a candidate there. Baselines change only with ROCKSLIDE_UPDATE_BASELINES=1.
//
// Tolerances: llvmpipe output is byte-identical across runs on one machine; a different SIMD
// path moves a few dozen pixels by 1 (docs/rendering.md). So a pixel counts as
// different only above 4 levels in some channel (that filters the +-1 noise entirely), and a
// test fails above 0.01 % of the pixels (48 of 800x600) for maps and charts: a few anti-aliased
// edge pixels may move, but one changed letter of a label (~100 px) fails. The 3-D views allow
// 0.03 %: many sub-pixel triangle edges, where rasteriser rounding differs first.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "SyntheticScene.hpp"
#include "render/BaselineCheck.hpp"
#include "render/Figures.hpp"
#include "render/ImageCompare.hpp"
#include "render/PngFile.hpp"
#include "tests/support/TestPaths.hpp"

namespace rockslide {
namespace {

const std::filesystem::path kBaselines =
    std::filesystem::path(ROCKSLIDE_SOURCE_DIR) / "tests/image/baselines";
const std::filesystem::path kOutput =
    std::filesystem::path(ROCKSLIDE_BINARY_DIR) / "image-test-output";

constexpr ImageTolerance kFlat{4, 0.01};
constexpr ImageTolerance k3d{4, 0.03};

FigureOptions small(const std::string& title = "") {
    return {800, 600, title};
}

template <class F>
RgbImage timed(const std::string& name, F&& render) {
    const auto t0 = std::chrono::steady_clock::now();
    RgbImage img = render();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[render time] %s: %.3f s\n", name.c_str(), s);
    ::testing::Test::RecordProperty("render_time_s", std::to_string(s));
    return img;
}

void expectMatches(const std::string& name, const RgbImage& img, const ImageTolerance& tol) {
    ASSERT_EQ(img.width, 800);
    ASSERT_EQ(img.height, 600);
    const BaselineResult r = checkAgainstBaselines(name, img, kBaselines, kOutput, tol);
    EXPECT_TRUE(r.passed) << r.message;
    std::printf("%s\n", r.message.c_str());
}

TEST(RenderFigures, SourcePartsMap) {
    const auto img = timed("fig05_source_parts", [] {
        return renderSourcePartsMap(synthetic::dem(), synthetic::parts(), synthetic::profiles(),
                                    synthetic::path(),
                                    small("Fig. 5  Source parts and profile lines"));
    });
    expectMatches("fig05_source_parts", img, kFlat);
}

TEST(RenderFigures, DepositMaps) {
    const auto img = timed("fig06_deposit_map", [] {
        return renderDepositMaps(synthetic::dem(), synthetic::variants(4), 0.0,
                                 small("Fig. 6  Deposit thickness by wall friction"));
    });
    expectMatches("fig06_deposit_map", img, kFlat);
}

TEST(RenderFigures, FrictionMap) {
    const auto img = timed("effect_friction_map", [] {
        return renderFrictionMap(synthetic::dem(), synthetic::friction(), small("Basal friction applied"));
    });
    expectMatches("effect_friction_map", img, kFlat);
}

TEST(RenderFigures, ErosionDepth) {
    const auto img = timed("effect_erosion_depth", [] {
        return renderErosionDepth(synthetic::dem(), synthetic::erosionDepth(), small("Depth eroded by the flow"));
    });
    expectMatches("effect_erosion_depth", img, kFlat);
}

TEST(RenderFigures, DiagnosisResidualMaps) {
    const auto img = timed("diagnosis_residual", [] {
        return renderResidualMaps(synthetic::dem(), synthetic::residual(false), synthetic::residual(true),
                                  "Before: seed ensemble", "After: velocity weakening", small("Residual thickness"));
    });
    expectMatches("diagnosis_residual", img, kFlat);
}

TEST(RenderFigures, DiagnosisMassAlongPath) {
    const auto img = timed("diagnosis_mass_along_path", [] {
        return renderMassAlongPath(synthetic::alongPath(), small("Deposit volume along the path"));
    });
    expectMatches("diagnosis_mass_along_path", img, kFlat);
}

TEST(RenderFigures, DiagnosisCandidates) {
    const auto img = timed("diagnosis_candidates", [] {
        return renderCandidateRanking(synthetic::candidates(), small("Candidates"));
    });
    expectMatches("diagnosis_candidates", img, kFlat);
}

TEST(RenderFigures, Deposit3d) {
    const auto img = timed("fig06_deposit_3d", [] {
        return renderDeposit3d(synthetic::mesh(), synthetic::variants(4), 215.0, 35.0,
                               small("Fig. 6  Deposit on the terrain by wall friction"));
    });
    expectMatches("fig06_deposit_3d", img, k3d);
}

TEST(RenderFigures, Profiles) {
    const auto img = timed("fig07_profiles", [] {
        return renderProfiles(synthetic::profilePanels(4),
                              {"friction 0.1", "friction 0.2", "friction 0.3", "friction 0.4"},
                              small("Fig. 7  Profiles by wall friction"));
    });
    expectMatches("fig07_profiles", img, kFlat);
}

TEST(RenderFigures, PartPositions) {
    const auto p = synthetic::particles();
    const auto img = timed("fig12_positions", [&] {
        return renderPartPositions(synthetic::dem(), p.part, synthetic::paperFrames(p),
                                   small("Fig. 12  Positions of parts I, II and III"));
    });
    expectMatches("fig12_positions", img, kFlat);
}

TEST(RenderFigures, SpeedPanels) {
    const auto p = synthetic::particles();
    const auto img = timed("fig13_velocity", [&] {
        return renderSpeedPanels(synthetic::dem(), synthetic::paperFrames(p), 40.0,
                                 small("Fig. 13  Particle speed"));
    });
    expectMatches("fig13_velocity", img, kFlat);
}

TEST(RenderFigures, SpeedFields) {
    const auto p = synthetic::particles();
    const auto img = timed("fig13_velocity_field", [&] {
        return renderSpeedFields(synthetic::dem(), synthetic::paperSpeedFields(p), 40.0,
                                 small("Fig. 13  Flow speed"));
    });
    expectMatches("fig13_velocity_field", img, kFlat);
}

TEST(RenderFigures, MonitorVelocity) {
    const auto img = timed("fig14_monitor_velocity", [] {
        MonitorSeries m = synthetic::monitors();
        m.frameNote = "X east, Y north, Z up";
        return renderMonitorVelocity(m, small("Fig. 14  Velocity of the monitoring points"));
    });
    expectMatches("fig14_monitor_velocity", img, kFlat);
}

TEST(RenderFigures, BrokenBonds) {
    const auto img =
        timed("fig15_broken_bonds", [] { return renderBrokenBonds(synthetic::bonds(), small()); });
    expectMatches("fig15_broken_bonds", img, kFlat);
}

TEST(RenderFigures, AnimationFrame) {
    const auto p = synthetic::particles();
    const auto img = timed("animation_frame", [&] {
        return renderAnimationFrame(synthetic::dem(), synthetic::frameAt(p, 20.0), 40.0, small());
    });
    expectMatches("animation_frame", img, kFlat);
}

// The tolerance must still catch a real change: the same chart with another title fails.
TEST(RenderFigures, ToleranceCatchesChangedTitle) {
    const auto a = renderBrokenBonds(synthetic::bonds(), small("Broken parallel bonds"));
    const auto b = renderBrokenBonds(synthetic::bonds(), small("Broken parallel bondz"));
    const ImageDifference d = compareImages(a, b, kFlat.channelThreshold);
    std::printf("one changed letter: %ld pixels (%.4f %%) differ\n", d.differentPixels,
                d.differentPercent);
    EXPECT_GT(d.differentPixels, 0);
    EXPECT_FALSE(d.within(kFlat)) << d.differentPercent << " % differ";
}

// A moved deposit changes the map by far more than the tolerance.
TEST(RenderFigures, ToleranceCatchesMovedDeposit) {
    const auto dem = synthetic::dem();
    const auto a = renderDepositMaps(dem, {{"a", synthetic::thickness(0)}}, 2.0, small("x"));
    const auto b = renderDepositMaps(dem, {{"a", synthetic::thickness(1)}}, 2.0, small("x"));
    EXPECT_FALSE(compareImages(a, b, kFlat.channelThreshold).within(kFlat));
}

// Identical input renders byte-identically within one process (llvmpipe is deterministic).
TEST(RenderFigures, Deterministic) {
    const auto a = renderBrokenBonds(synthetic::bonds(), small());
    const auto b = renderBrokenBonds(synthetic::bonds(), small());
    EXPECT_EQ(a.rgb, b.rgb);
}

}  // namespace
}  // namespace rockslide
