// Unit tests of the render library's checks: image comparison, blank/black-render detection,
// PNG round trip with provenance text chunks, corrupt PNG input, the baseline workflow
// (candidate, alternates, test + diff images, explicit update only), the GL context and fonts.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "../image/SyntheticScene.hpp"
#include "pipeline/Errors.hpp"
#include "render/BaselineCheck.hpp"
#include "render/Figures.hpp"
#include "render/ImageCompare.hpp"
#include "render/OffscreenContext.hpp"
#include "render/PngFile.hpp"
#include "tests/support/TestPaths.hpp"

namespace rockslide {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
    const fs::path p = fs::path(ROCKSLIDE_BINARY_DIR) / "unit-render" / name;
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
}

RgbImage gradient(int w, int h) {
    RgbImage img(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            auto* p = img.pixel(x, y);
            p[0] = static_cast<std::uint8_t>(x * 255 / (w - 1));
            p[1] = static_cast<std::uint8_t>(y * 255 / (h - 1));
            p[2] = 128;
        }
    return img;
}

TEST(ImageCompare, CountsPixelsAboveTheChannelThreshold) {
    RgbImage a = gradient(40, 30), b = a;
    b.pixel(3, 4)[1] += 2;  // within a threshold of 2
    b.pixel(5, 6)[2] += 3;  // above it
    b.pixel(7, 8)[0] = 0;   // far above
    const auto d = compareImages(a, b, 2);
    EXPECT_TRUE(d.sameSize);
    EXPECT_EQ(d.differentPixels, 2);
    EXPECT_NEAR(d.differentPercent, 100.0 * 2 / 1200, 1e-12);
    EXPECT_EQ(d.maxChannelDifference, a.pixel(7, 8)[0]);
    EXPECT_EQ(d.diff.pixel(5, 6)[0], 255);  // marked red
    EXPECT_EQ(d.diff.pixel(5, 6)[1], 0);
    EXPECT_TRUE(d.within({2, 0.2}));
    EXPECT_FALSE(d.within({2, 0.1}));
}

TEST(ImageCompare, DifferentSizesNeverMatch) {
    const auto d = compareImages(gradient(40, 30), gradient(40, 31), 255);
    EXPECT_FALSE(d.sameSize);
    EXPECT_FALSE(d.within({255, 100}));
}

TEST(RenderCheck, BlackImageIsDetected) {
    RgbImage black(200, 100, 0);
    try {
        requireRendered(black, "test figure");
        FAIL() << "a black image passed";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("black"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("test figure"), std::string::npos) << e.what();
    }
}

TEST(RenderCheck, FlatBackgroundIsDetected) {
    EXPECT_THROW(requireRendered(RgbImage(200, 100, 255), "empty view"), Error);
    RgbImage almostFlat(200, 100, 255);
    almostFlat.pixel(10, 10)[0] = 0;  // one stray pixel is not a figure
    EXPECT_THROW(requireRendered(almostFlat, "empty view"), Error);
    EXPECT_THROW(requireRendered(RgbImage(), "no image"), Error);
}

TEST(RenderCheck, RealFigurePasses) {
    const auto img = renderBrokenBonds(synthetic::bonds(), {400, 300, ""});
    EXPECT_NO_THROW(requireRendered(img, "fig15"));
    const auto s = imageStats(img);
    EXPECT_GT(s.meanLuminance, 200);  // white paper with black lines
    EXPECT_GT(s.distinctColours, 10);
}

namespace {
// Pixels within `tol` of `rgb` (0..1 each channel).
int pixelsNear(const RgbImage& img, std::array<double, 3> rgb, int tol) {
    int n = 0;
    for (std::size_t i = 0; i + 2 < img.rgb.size(); i += 3) {
        bool near = true;
        for (int c = 0; c < 3; ++c) near = near && std::abs(int(img.rgb[i + c]) - int(rgb[c] * 255)) <= tol;
        n += near;
    }
    return n;
}
}  // namespace

// Any number of source parts: Fig. 15 draws one line per part in the part's colour (the fourth
// orange, after red, green, purple) and one part only in red.
TEST(RenderCheck, BrokenBondsDrawOneLinePerPartForAnyCount) {
    BondSeries three = synthetic::bonds();
    const std::size_t T = three.time.size();
    BondSeries four = three, one = three;
    four.brokenByPart.clear();
    one.brokenByPart.clear();
    for (std::size_t t = 0; t < T; ++t) {
        for (int k = 0; k < 3; ++k) four.brokenByPart.push_back(three.brokenByPart[t * 3 + k]);
        four.brokenByPart.push_back(0.5 * three.broken[t]);
        one.brokenByPart.push_back(three.broken[t]);
    }
    const std::array<double, 3> orange{1.00, 0.50, 0.05}, red{0.84, 0.15, 0.16}, green{0.17, 0.63, 0.17};
    FigureOptions opt{800, 600, ""};
    opt.partNames = {"A", "B", "C", "D"};
    const RgbImage img4 = renderBrokenBonds(four, opt);
    EXPECT_GT(pixelsNear(img4, orange, 40), 50);
    EXPECT_EQ(pixelsNear(renderBrokenBonds(three, {800, 600, ""}), orange, 40), 0);
    opt.partNames = {"1"};
    const RgbImage img1 = renderBrokenBonds(one, opt);
    EXPECT_GT(pixelsNear(img1, red, 40), 50);
    EXPECT_EQ(pixelsNear(img1, green, 40), 0);
    four.brokenByPart.pop_back();
    EXPECT_THROW(renderBrokenBonds(four, opt), std::exception);
}

TEST(OffscreenContext, ReportsAGlVersion) {
    OffscreenContext ctx(64, 48);
    EXPECT_FALSE(ctx.glVersion().empty());
    EXPECT_NE(ctx.glRenderer().find("llvmpipe"), std::string::npos) << ctx.glRenderer();
    EXPECT_THROW(OffscreenContext(4, 4), Error);
}

TEST(Fonts, TextRendersThroughFreeType) {
    const auto blank = renderTextSample("", 24, 300, 80);
    const auto text = renderTextSample("Wenjiagou 4170 m", 24, 300, 80);
    long darkBlank = 0, darkText = 0;
    int minX = 300, maxX = 0;
    for (int y = 0; y < 80; ++y)
        for (int x = 0; x < 300; ++x) {
            if (blank.pixel(x, y)[0] < 128) ++darkBlank;
            if (text.pixel(x, y)[0] < 128) {
                ++darkText;
                minX = std::min(minX, x);
                maxX = std::max(maxX, x);
            }
        }
    EXPECT_EQ(darkBlank, 0);
    EXPECT_GT(darkText, 300);     // glyph strokes, not a stray pixel
    EXPECT_GT(maxX - minX, 120);  // a line of 16 characters at 24 px is wide
    EXPECT_LT(maxX - minX, 300);
}

TEST(PngFile, RoundTripKeepsPixelsAndProvenance) {
    const auto dir = scratch("png");
    const auto img = gradient(64, 32);
    writePng(dir / "a.png", img,
             {{"rockslide_stage", "render"}, {"rockslide_config_hash", "abc123"}});
    EXPECT_EQ(readPng(dir / "a.png").rgb, img.rgb);
    const auto text = readPngText(dir / "a.png");
    EXPECT_EQ(text.at("rockslide_stage"), "render");
    EXPECT_EQ(text.at("rockslide_config_hash"), "abc123");
    // Atomic: no temporary file left next to it.
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        (void)e;
        ++files;
    }
    EXPECT_EQ(files, 1);
}

TEST(PngFile, CorruptInputThrowsIoErrorNamingTheFile) {
    const auto dir = scratch("corrupt");
    std::ofstream(dir / "junk.png") << "this is not a png";
    try {
        readPng(dir / "junk.png");
        FAIL();
    } catch (const IoError& e) {
        EXPECT_EQ(e.file(), (dir / "junk.png").string());
    }
    EXPECT_THROW(readPng(dir / "missing.png"), IoError);
    // A PNG cut short after its header.
    writePng(dir / "ok.png", gradient(64, 32));
    std::string bytes;
    {
        std::ifstream in(dir / "ok.png", std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    std::ofstream(dir / "cut.png", std::ios::binary) << bytes.substr(0, 40);
    EXPECT_THROW(readPng(dir / "cut.png"), IoError);
    EXPECT_THROW(writePng(dir / "empty.png", RgbImage()), IoError);
}

class Baselines : public ::testing::Test {
  protected:
    void SetUp() override { unsetenv("ROCKSLIDE_UPDATE_BASELINES"); }
    void TearDown() override { unsetenv("ROCKSLIDE_UPDATE_BASELINES"); }
};

TEST_F(Baselines, MissingBaselineFailsAndWritesACandidate) {
    const auto dir = scratch("missing");
    const auto r =
        checkAgainstBaselines("fig", gradient(32, 32), dir / "base", dir / "out", {2, 0});
    EXPECT_FALSE(r.passed);
    EXPECT_TRUE(fs::exists(dir / "out/fig.png"));
    EXPECT_FALSE(fs::exists(dir / "base/fig.png"));  // never created on its own
}

TEST_F(Baselines, AlternateBaselineIsAccepted) {
    const auto dir = scratch("alternates");
    RgbImage other = gradient(32, 32);
    for (auto& v : other.rgb) v = static_cast<std::uint8_t>(255 - v);
    writePng(dir / "base/fig.png", other);
    writePng(dir / "base/fig_1.png", gradient(32, 32));
    const auto r =
        checkAgainstBaselines("fig", gradient(32, 32), dir / "base", dir / "out", {2, 0});
    EXPECT_TRUE(r.passed) << r.message;
    EXPECT_EQ(r.bestBaseline.filename(), "fig_1.png");
    EXPECT_FALSE(fs::exists(dir / "out/fig.diff.png"));
}

TEST_F(Baselines, FailureWritesTestAndDiffImages) {
    const auto dir = scratch("failure");
    writePng(dir / "base/fig.png", gradient(32, 32));
    RgbImage changed = gradient(32, 32);
    for (int x = 0; x < 32; ++x) changed.pixel(x, 5)[2] = 0;  // one row changed: 3.1 %
    const auto r = checkAgainstBaselines("fig", changed, dir / "base", dir / "out", {4, 1.0});
    EXPECT_FALSE(r.passed);
    EXPECT_EQ(r.best.differentPixels, 32);
    EXPECT_TRUE(fs::exists(dir / "out/fig.test.png"));
    EXPECT_TRUE(fs::exists(dir / "out/fig.diff.png"));
    EXPECT_EQ(readPng(dir / "out/fig.test.png").rgb, changed.rgb);
    // Within a looser tolerance the same change passes.
    EXPECT_TRUE(checkAgainstBaselines("fig", changed, dir / "base", dir / "out", {4, 5.0}).passed);
}

TEST_F(Baselines, UpdateOnlyWhenExplicitlyRequested) {
    const auto dir = scratch("update");
    setenv("ROCKSLIDE_UPDATE_BASELINES", "yes", 1);  // not "1": ignored
    EXPECT_FALSE(
        checkAgainstBaselines("fig", gradient(32, 32), dir / "base", dir / "out", {2, 0}).passed);
    EXPECT_FALSE(fs::exists(dir / "base/fig.png"));
    setenv("ROCKSLIDE_UPDATE_BASELINES", "1", 1);
    EXPECT_TRUE(
        checkAgainstBaselines("fig", gradient(32, 32), dir / "base", dir / "out", {2, 0}).passed);
    EXPECT_EQ(readPng(dir / "base/fig.png").rgb, gradient(32, 32).rgb);
}

TEST(FigureInput, BadInputIsRejectedWithAReason) {
    const auto dem = synthetic::dem();
    EXPECT_THROW(renderDepositMaps(dem, {}, 0, {400, 300, ""}), Error);
    Raster zero = synthetic::thickness(0);
    std::fill(zero.data().begin(), zero.data().end(), 0.0);
    EXPECT_THROW(renderDepositMaps(dem, {{"zero", zero}}, 0, {400, 300, ""}), Error);
    BondSeries bad = synthetic::bonds();
    bad.broken.pop_back();
    EXPECT_THROW(renderBrokenBonds(bad, {400, 300, ""}), Error);
    MonitorSeries m = synthetic::monitors();
    m.velocity.resize(m.velocity.size() - 1);
    EXPECT_THROW(renderMonitorVelocity(m, {400, 300, ""}), Error);
    const auto p = synthetic::particles();
    std::vector<int> shortParts(p.part.begin(), p.part.end() - 1);
    EXPECT_THROW(renderPartPositions(dem, shortParts, synthetic::paperFrames(p), {400, 300, ""}),
                 Error);
}

}  // namespace
}  // namespace rockslide
