// Plan-view figures: Fig. 5 (source parts), Fig. 6/8/10 plan maps (deposit thickness),
// Fig. 12 (part positions), Fig. 13 (speed: gridded field or particles) and the animation
// frames. Every map carries the scale bar and north arrow of addMapFurniture.
#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageActor.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "pipeline/Errors.hpp"
#include "render/Figures.hpp"
#include "render/ImageCompare.hpp"
#include "render/OffscreenContext.hpp"
#include "render/detail/VtkFigure.hpp"
#include "terrain/TerrainAnalysis.hpp"

namespace rockslide {

using namespace detail;

namespace {

constexpr double kTitleStrip = 0.93;  // panels end here; the title sits above
constexpr double kSideStrip = 0.80;   // panels end here; legends and colour bars sit right of it

void requireDem(const Raster& dem, const std::string& what) {
    if (dem.cols() < 3 || dem.rows() < 3)
        throw Error(what + ": the DEM has " + std::to_string(dem.cols()) + "x" +
                    std::to_string(dem.rows()) + " cells; at least 3x3 are needed");
    if (dem.data().size() != static_cast<std::size_t>(dem.cols()) * dem.rows())
        throw Error(what + ": the DEM's data does not match its size");
}

// The frame renderer (whole window): white background, figure title.
vtkSmartPointer<vtkRenderer> frameRenderer(vtkGenericOpenGLRenderWindow* win,
                                           const std::string& title, int height) {
    auto ren = addRenderer(win, 0, 0, 1, 1);
    addText(ren, title, 0.5, 0.5 * (1 + kTitleStrip), fontPx(height, 30), true, 1);
    return ren;
}

double viewportAspect(const std::array<double, 4>& vp, const FigureOptions& opt) {
    return ((vp[2] - vp[0]) * opt.width) / ((vp[3] - vp[1]) * opt.height);
}

std::vector<double> elevationLevels(const Raster& dem, double& interval) {
    double lo = INFINITY, hi = -INFINITY;
    for (double v : dem.data())
        if (std::isfinite(v)) {
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
    std::vector<double> levels;
    if (!(hi > lo)) return levels;
    interval = niceNumber((hi - lo) / 12.0);
    for (double z = std::ceil(lo / interval) * interval; z <= hi; z += interval)
        levels.push_back(z);
    return levels;
}

// Hillshade (with optional per-cell colours already blended in) plus light elevation contours.
void addPlanBase(vtkRenderer* ren, const Raster& dem,
                 const std::vector<std::array<std::uint8_t, 3>>& colours, bool contours) {
    ren->AddActor(rasterImage(dem, colours, 0.0));
    if (contours) {
        double interval = 0;
        const auto levels = elevationLevels(dem, interval);
        if (!levels.empty())
            ren->AddActor(
                contourLines(dem, levels, std::nan(""), 0.5, {0.45, 0.32, 0.20}, 1.0, 0.55));
    }
}

std::string elevationContourNote(const Raster& dem) {
    double interval = 0;
    elevationLevels(dem, interval);
    return interval > 0 ? "Elevation contours: " + formatNumber(interval) + " m" : "";
}

// Scale bar and north arrow: what every plan map carries (one helper for all map figures).
void addMapFurniture(vtkRenderer* ren, const Extent& e, int fontSize, int arrowFontSize = 0) {
    addScaleBar(ren, e.minX, e.maxX, e.minY, e.maxY, 20, fontSize);
    addNorthArrow(ren, e.minX, e.maxX, e.minY, e.maxY, 20, arrowFontSize > 0 ? arrowFontSize : fontSize);
}

std::string timeLabel(double t) {
    return "t = " + formatNumber(t, std::abs(t - std::round(t)) < 1e-6 ? 0 : 1) + " s";
}

// The column count that draws the map largest: each panel keeps ~15 % of its height for its
// label, and the map must fit both ways.
int panelColumns(int n, const Extent& e, const FigureOptions& opt) {
    const double W = kSideStrip * opt.width, H = kTitleStrip * opt.height;
    int best = 1;
    double bestScale = 0;
    for (int cols = 1; cols <= n; ++cols) {
        const int rows = (n + cols - 1) / cols;
        const double scale =
            std::min(W / cols / (e.maxX - e.minX), 0.85 * H / rows / (e.maxY - e.minY));
        if (scale > bestScale * 1.0001) {
            bestScale = scale;
            best = cols;
        }
    }
    return best;
}

void requireFrame(const ParticleFrame& f, const std::string& what) {
    if (f.position.empty())
        throw Error(what + ": the frame at " + timeLabel(f.time) + " has no particles");
    if (!f.velocity.empty() && f.velocity.size() != f.position.size())
        throw Error(what + ": the frame at " + timeLabel(f.time) + " has " +
                    std::to_string(f.position.size()) + " positions but " +
                    std::to_string(f.velocity.size()) + " velocities");
}

std::vector<std::array<double, 3>> planPoints(const ParticleFrame& f) {
    std::vector<std::array<double, 3>> xyz(f.position.size());
    // Flattened to one height above the map so every particle is drawn over the relief.
    for (std::size_t i = 0; i < f.position.size(); ++i)
        xyz[i] = {f.position[i].x(), f.position[i].y(), 10.0};
    return xyz;
}

double pointSize(const FigureOptions& opt, std::size_t n, int panels) {
    const double base = 9.0 * opt.height / 1200.0 / std::sqrt(double(std::max(1, panels)));
    return std::clamp(base * (n > 5000 ? 0.7 : 1.0), 3.0, 10.0);
}

// Particle panels, shared by Fig. 12, Fig. 13 and the animation frames.
template <class ColourOf>
RgbImage particlePanels(const Raster& dem, const std::vector<ParticleFrame>& frames,
                        const FigureOptions& opt, const std::string& defaultTitle,
                        ColourOf colourOf, const std::function<void(vtkRenderer*)>& side,
                        const std::string& what) {
    requireDem(dem, what);
    if (frames.empty()) throw Error(what + ": no frames to draw");
    for (const auto& f : frames) requireFrame(f, what);
    OffscreenContext ctx(opt.width, opt.height);
    auto* win = windowOf(ctx);
    auto frame = frameRenderer(win, opt.title.empty() ? defaultTitle : opt.title, opt.height);
    side(frame);
    const auto base = hillshadeColours(illumination(dem).data());
    const Extent e = rasterExtent(dem);
    const int n = int(frames.size());
    const auto vps = panelGrid(n, panelColumns(n, e, opt), 0.0, 0.0, kSideStrip, kTitleStrip);
    for (int i = 0; i < n; ++i) {
        auto ren = addRenderer(win, vps[i][0], vps[i][1], vps[i][2], vps[i][3]);
        addPlanBase(ren, dem, base, false);
        const auto& f = frames[i];
        std::vector<Rgb> colours(f.position.size());
        for (std::size_t k = 0; k < f.position.size(); ++k) colours[k] = colourOf(f, k);
        ren->AddActor(pointCloud(planPoints(f), colours, pointSize(opt, f.position.size(), n)));
        const int fs = fontPx(opt.height, n > 4 ? 20 : 24);
        addText(ren,
                n > 1 ? "(" + std::string(1, char('a' + i)) + ") " + timeLabel(f.time)
                      : timeLabel(f.time),
                0.03, 0.95, fs, true, 0);
        if (i == 0) addMapFurniture(ren, e, fontPx(opt.height, n > 4 ? 15 : 18));
        fitPlanCamera(ren, e.minX, e.maxX, e.minY, e.maxY, viewportAspect(vps[i], opt), 0.08);
    }
    RgbImage img = ctx.capture();
    requireRendered(img, what);
    return img;
}

// One panel of a gridded field: its label and the field (any grid covering the DEM). With
// `extendedField`, the contours are drawn from it (the field carried past its region) and kept
// over cells of `field` above the display threshold only.
struct FieldPanel {
    std::string label;
    const Raster* field;
    const Raster* extendedField = nullptr;
};

// The field carried `passes` cells past the cells above `threshold` (each pass gives a cell
// under it the mean of its neighbours above it), so contour lines of it do not run along the
// region's edge where the field drops to "none".
Raster extendPastEdge(const Raster& f, double threshold, int passes) {
    Raster out = f;
    std::vector<char> has(f.data().size());
    for (std::size_t k = 0; k < has.size(); ++k) has[k] = f.data()[k] > threshold;
    for (int p = 0; p < passes; ++p) {
        std::vector<char> next = has;
        Raster prev = out;
        for (int r = 0; r < f.rows(); ++r)
            for (int c = 0; c < f.cols(); ++c) {
                const std::size_t k = std::size_t(r) * f.cols() + c;
                if (has[k]) continue;
                double sum = 0;
                int n = 0;
                for (int dr = -1; dr <= 1; ++dr)
                    for (int dc = -1; dc <= 1; ++dc) {
                        const int r2 = r + dr, c2 = c + dc;
                        if (r2 < 0 || c2 < 0 || r2 >= f.rows() || c2 >= f.cols()) continue;
                        const std::size_t k2 = std::size_t(r2) * f.cols() + c2;
                        if (has[k2]) {
                            sum += prev.data()[k2];
                            ++n;
                        }
                    }
                if (n > 0) {
                    out.data()[k] = sum / n;
                    next[k] = 1;
                }
            }
        has = std::move(next);
    }
    return out;
}

// Panels of gridded fields (deposit thickness, flow speed) blended over the hillshade on one
// colour scale, with contour lines of the field at `levels`; colour bar and note beside them.
RgbImage fieldPanels(const Raster& dem, const std::vector<FieldPanel>& panels,
                     vtkSmartPointer<vtkLookupTable> lut, double minShown,
                     const std::vector<double>& levels, const std::string& barTitle,
                     const std::string& note, const FigureOptions& opt,
                     const std::string& defaultTitle, const std::string& what) {
    OffscreenContext ctx(opt.width, opt.height);
    auto* win = windowOf(ctx);
    auto frame = frameRenderer(win, opt.title.empty() ? defaultTitle : opt.title, opt.height);
    const int fs = fontPx(opt.height, 20);
    addScalarBar(frame, lut, barTitle, kSideStrip + 0.03, 0.25, 0.12, 0.6, fs);
    addText(frame, note, kSideStrip + 0.01, 0.18, fontPx(opt.height, 17), false, 0);
    const auto shade = hillshadeColours(illumination(dem).data());
    const Extent e = rasterExtent(dem);
    const int n = int(panels.size());
    const auto vps = panelGrid(n, panelColumns(n, e, opt), 0.0, 0.0, kSideStrip, kTitleStrip);
    for (int i = 0; i < n; ++i) {
        const Raster& field = *panels[i].field;
        auto colours = shade;
        for (int r = 0; r < dem.rows(); ++r)
            for (int c = 0; c < dem.cols(); ++c) {
                const double t = field.sampleInside(dem.cellCenterX(c), dem.cellCenterY(r));
                if (!(t > minShown)) continue;
                auto& px = colours[static_cast<std::size_t>(r) * dem.cols() + c];
                px = blendOverRelief(px, lutColour(lut, t), 0.85);
            }
        auto ren = addRenderer(win, vps[i][0], vps[i][1], vps[i][2], vps[i][3]);
        addPlanBase(ren, dem, colours, false);
        if (!levels.empty()) {
            if (panels[i].extendedField) {
                Raster shown = field.likeThis(0.0);
                for (std::size_t k = 0; k < shown.data().size(); ++k) shown.data()[k] = field.data()[k] > minShown ? 1.0 : 0.0;
                ren->AddActor(contourLines(*panels[i].extendedField, levels, 0.0, 5.0, {0.1, 0.05, 0.05}, 1.2, 0.9, &shown));
            } else {
                ren->AddActor(contourLines(field, levels, 0.0, 5.0, {0.1, 0.05, 0.05}, 1.2, 0.9));
            }
        }
        const int tfs = fontPx(opt.height, n > 4 ? 20 : 24);
        addText(ren, n > 1 ? "(" + std::string(1, char('a' + i)) + ") " + panels[i].label : panels[i].label,
                0.03, 0.95, tfs, true, 0);
        if (n <= 4 || i == 0) addMapFurniture(ren, e, fontPx(opt.height, n > 1 ? 16 : 20));
        fitPlanCamera(ren, e.minX, e.maxX, e.minY, e.maxY, viewportAspect(vps[i], opt), 0.08);
    }
    RgbImage img = ctx.capture();
    requireRendered(img, what);
    return img;
}

double speedOf(const ParticleFrame& f, std::size_t k) {
    return f.velocity.empty() ? 0.0 : f.velocity[k].norm();
}

}  // namespace

RgbImage renderSourcePartsMap(const Raster& dem, const Raster& parts,
                              const std::vector<ProfileTrack>& profiles,
                              const std::vector<std::array<double, 2>>& path,
                              const FigureOptions& opt) {
    const std::string what = "Fig. 5 (source parts)";
    requireDem(dem, what);
    if (parts.cols() == 0) throw Error(what + ": the source-parts raster is empty");
    OffscreenContext ctx(opt.width, opt.height);
    auto* win = windowOf(ctx);
    auto frame = frameRenderer(
        win, opt.title.empty() ? "Source parts and profile lines" : opt.title, opt.height);

    // Part colours blended over the relief; the area of each part from its cell count.
    auto colours = hillshadeColours(illumination(dem).data());
    // Parts 1..P, P the largest id in the raster.
    int partCount = 0;
    for (int r = 0; r < parts.rows(); ++r)
        for (int c = 0; c < parts.cols(); ++c) {
            const double v = parts.at(c, r);
            if (std::isfinite(v) && v >= 0.5) partCount = std::max(partCount, int(std::lround(v)));
        }
    if (partCount == 0) throw Error(what + ": the source-parts raster holds no cell of a part (ids 1..P)");
    std::vector<double> area(static_cast<std::size_t>(partCount) + 1, 0.0);
    for (int r = 0; r < parts.rows(); ++r)
        for (int c = 0; c < parts.cols(); ++c) {
            const double v = parts.at(c, r);
            if (std::isfinite(v) && v >= 0.5) area[static_cast<std::size_t>(std::lround(v))] += parts.cellSize() * parts.cellSize();
        }
    for (int r = 0; r < dem.rows(); ++r)
        for (int c = 0; c < dem.cols(); ++c) {
            const double x = dem.cellCenterX(c), y = dem.cellCenterY(r);
            if (!parts.contains(x, y)) continue;
            const int pc =
                std::clamp(int((x - parts.originX()) / parts.cellSize()), 0, parts.cols() - 1);
            const int pr =
                std::clamp(int((parts.originY() - y) / parts.cellSize()), 0, parts.rows() - 1);
            const double v = parts.at(pc, pr);
            if (!std::isfinite(v) || v < 0.5) continue;
            auto& px = colours[static_cast<std::size_t>(r) * dem.cols() + c];
            px = blendOverRelief(px, partColour(int(std::lround(v))), 0.75);
        }
    const Extent e = rasterExtent(dem);
    const std::array<double, 4> vp{0.0, 0.0, kSideStrip, kTitleStrip};
    auto ren = addRenderer(win, vp[0], vp[1], vp[2], vp[3]);
    addPlanBase(ren, dem, colours, true);

    // The travel path, under the profile lines.
    const Rgb pathColour{0.08, 0.30, 0.75};
    if (path.size() >= 2) {
        vtkNew<vtkPoints> pts;
        vtkNew<vtkCellArray> line;
        line->InsertNextCell(static_cast<vtkIdType>(path.size()));
        for (std::size_t i = 0; i < path.size(); ++i) {
            pts->InsertNextPoint(path[i][0], path[i][1], 4);
            line->InsertCellPoint(static_cast<vtkIdType>(i));
        }
        vtkNew<vtkPolyData> pd;
        pd->SetPoints(pts);
        pd->SetLines(line);
        vtkNew<vtkPolyDataMapper> mapper;
        mapper->SetInputData(pd);
        vtkNew<vtkActor> actor;
        actor->SetMapper(mapper);
        actor->GetProperty()->SetColor(pathColour.r, pathColour.g, pathColour.b);
        actor->GetProperty()->SetLineWidth(static_cast<float>(2.5 * opt.height / 1200.0 + 0.5));
        actor->GetProperty()->LightingOff();
        ren->AddActor(actor);
    }

    // Profile lines with their end labels (I and I' for "I-I'").
    const int fs = fontPx(opt.height, 22);
    const double diag = std::hypot(e.maxX - e.minX, e.maxY - e.minY);
    for (const auto& p : profiles) {
        vtkNew<vtkPoints> pts;
        pts->InsertNextPoint(p.fromX, p.fromY, 5);
        pts->InsertNextPoint(p.toX, p.toY, 5);
        vtkNew<vtkCellArray> lines;
        const vtkIdType seg[2] = {0, 1};
        lines->InsertNextCell(2, seg);
        vtkNew<vtkPolyData> pd;
        pd->SetPoints(pts);
        pd->SetLines(lines);
        vtkNew<vtkPolyDataMapper> mapper;
        mapper->SetInputData(pd);
        vtkNew<vtkActor> actor;
        actor->SetMapper(mapper);
        actor->GetProperty()->SetColor(0.05, 0.05, 0.05);
        actor->GetProperty()->SetLineWidth(static_cast<float>(3.0 * opt.height / 1200.0 + 0.5));
        actor->GetProperty()->LightingOff();
        ren->AddActor(actor);
        const double len = std::hypot(p.toX - p.fromX, p.toY - p.fromY);
        if (len <= 0) throw Error(what + ": profile " + p.name + " has zero length");
        const double ux = (p.toX - p.fromX) / len, uy = (p.toY - p.fromY) / len;
        const double off = 0.025 * diag;
        const auto dash = p.name.find('-');
        const std::string a = dash == std::string::npos ? p.name : p.name.substr(0, dash);
        const std::string b = dash == std::string::npos ? p.name + "'" : p.name.substr(dash + 1);
        addWorldText(ren, a, p.fromX - ux * off, p.fromY - uy * off, 6, fs, true, 1);
        addWorldText(ren, b, p.toX + ux * off, p.toY + uy * off, 6, fs, true, 1);
    }
    addMapFurniture(ren, e, fontPx(opt.height, 20), fontPx(opt.height, 22));
    fitPlanCamera(ren, e.minX, e.maxX, e.minY, e.maxY, viewportAspect(vp, opt), 0.04);

    const int lfs = fontPx(opt.height, 22);
    std::vector<std::pair<std::string, Rgb>> legend;
    for (int k = 1; k <= partCount; ++k)
        legend.push_back({"Part " + partName(opt, k) + "  (" +
                              formatNumber(area[static_cast<std::size_t>(k)] / 1e6, 3) + " km\xc2\xb2)",
                          partColour(k)});
    addText(frame, "Source", kSideStrip + 0.01, 0.86, lfs, true, 0);
    addLegend(frame, legend, kSideStrip + 0.01, 0.84, lfs, opt.height);
    addText(frame, "\xe2\x80\x94  profile line", kSideStrip + 0.01, 0.62, lfs, false, 0);
    if (path.size() >= 2)
        addText(frame, "\xe2\x80\x94  travel path", kSideStrip + 0.01, 0.585, lfs, false, 0,
                pathColour);
    addText(frame, elevationContourNote(dem), kSideStrip + 0.01, 0.54, fontPx(opt.height, 18),
            false, 0);
    RgbImage img = ctx.capture();
    requireRendered(img, what);
    return img;
}

RgbImage renderDepositMaps(const Raster& dem, const std::vector<DepositVariant>& variants,
                           double contourInterval, const FigureOptions& opt) {
    const std::string what = "deposit maps";
    requireDem(dem, what);
    if (variants.empty()) throw Error(what + ": no variants to draw");
    double maxT = 0;
    for (const auto& v : variants) {
        if (v.thickness.cols() == 0)
            throw Error(what + ": variant '" + v.label + "' has no thickness raster");
        for (double t : v.thickness.data())
            if (std::isfinite(t)) maxT = std::max(maxT, t);
    }
    if (!(maxT > 0)) throw Error(what + ": every variant's deposit thickness is zero");
    const double colourMax = niceCeil(maxT);
    if (contourInterval <= 0) contourInterval = niceNumber(colourMax / 5.0);
    std::vector<double> levels;
    for (double l = contourInterval; l <= maxT + 1e-9; l += contourInterval) levels.push_back(l);
    std::vector<FieldPanel> panels;
    for (const auto& v : variants) panels.push_back({v.label, &v.thickness});
    // Thin films below this are noise of the particle-to-grid spreading, not deposit.
    return fieldPanels(dem, panels, thicknessLut(colourMax), std::max(0.05, 0.01 * maxT), levels,
                       "Thickness (m)", "Contours every " + formatNumber(contourInterval) + " m",
                       opt, "Deposit thickness", what);
}

RgbImage renderFrictionMap(const Raster& dem, const Raster& friction, const FigureOptions& opt) {
    const std::string what = "friction map";
    requireDem(dem, what);
    if (friction.cols() == 0) throw Error(what + ": the friction raster is empty");
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double mu : friction.data())
        if (std::isfinite(mu)) lo = std::min(lo, mu), hi = std::max(hi, mu);
    if (!(hi >= lo)) throw Error(what + ": the friction raster has no value");
    // One friction everywhere: a scale from 0, so the colour still reads as a value.
    if (hi - lo < 1e-9) lo = 0.0;
    const double interval = niceNumber((hi - lo) / 5.0);
    std::vector<double> levels;
    for (double l = std::ceil(lo / interval) * interval; l < hi - 1e-9; l += interval)
        if (l > lo + 1e-9) levels.push_back(l);
    auto lut = thicknessLut(hi);
    lut->SetTableRange(lo, hi);
    // Every cell with a value is coloured (the friction is everywhere): minShown below lo.
    return fieldPanels(dem, {{"Wall friction applied", &friction}}, lut, lo - 1.0, levels, "Friction (1)",
                       "From " + formatNumber(lo, 3) + " to " + formatNumber(hi, 3) + "\nContours every " +
                           formatNumber(interval),
                       opt, "Basal friction", what);
}

RgbImage renderErosionDepth(const Raster& dem, const Raster& depth, const FigureOptions& opt) {
    const std::string what = "erosion depth map";
    requireDem(dem, what);
    if (depth.cols() == 0) throw Error(what + ": the erosion depth raster is empty");
    double maxD = 0.0, volume = 0.0;
    for (double d : depth.data())
        if (std::isfinite(d)) maxD = std::max(maxD, d), volume += std::max(d, 0.0) * depth.cellSize() * depth.cellSize();
    if (!(maxD > 0)) throw Error(what + ": nothing was eroded (the erosion depth is zero everywhere)");
    const double colourMax = niceCeil(maxD), interval = niceNumber(colourMax / 5.0);
    std::vector<double> levels;
    for (double l = interval; l <= maxD + 1e-9; l += interval) levels.push_back(l);
    return fieldPanels(dem, {{"Depth eroded from the bed", &depth}}, thicknessLut(colourMax), 0.01, levels,
                       "Depth (m)",
                       "Eroded: " + formatNumber(volume / 1e6, 3) + " million m\xc2\xb3\nContours every " +
                           formatNumber(interval) + " m\nNot coloured: under 1 cm",
                       opt, "Basal entrainment", what);
}

RgbImage renderResidualMaps(const Raster& dem, const Raster& before, const Raster& after,
                            const std::string& beforeLabel, const std::string& afterLabel, const FigureOptions& opt) {
    const std::string what = "residual thickness map";
    requireDem(dem, what);
    if (before.cols() == 0) throw Error(what + ": the residual raster is empty");
    double maxAbs = 0;
    for (const Raster* r : {&before, &after})
        for (double v : r->data())
            if (std::isfinite(v)) maxAbs = std::max(maxAbs, std::abs(v));
    if (!(maxAbs > 0)) throw Error(what + ": the residual is zero everywhere");
    const double scale = niceCeil(maxAbs);
    // Cells within 5 % of the scale are left as relief (NaN is never coloured).
    auto shown = [&](const Raster& r) {
        Raster out = r;
        for (double& v : out.data())
            if (!(std::abs(v) >= 0.05 * scale)) v = std::nan("");
        return out;
    };
    const Raster b = shown(before), a = after.cols() ? shown(after) : Raster();
    std::vector<FieldPanel> panels = {{beforeLabel, &b}};
    if (after.cols()) panels.push_back({afterLabel, &a});
    auto volume = [](const Raster& r, int sign) {
        double v = 0;
        for (double x : r.data())
            if (std::isfinite(x) && x * sign > 0) v += x;
        return v * r.cellSize() * r.cellSize();
    };
    std::string note = "Red: simulated too thick\nBlue: too thin\nNot coloured: under " + formatNumber(0.05 * scale) +
                       " m\nBefore: +" + formatNumber(volume(before, 1), 0) + " / " + formatNumber(volume(before, -1), 0) +
                       " m\xc2\xb3";
    if (after.cols())
        note += "\nAfter: +" + formatNumber(volume(after, 1), 0) + " / " + formatNumber(volume(after, -1), 0) + " m\xc2\xb3";
    return fieldPanels(dem, panels, divergingLut(scale), -2 * scale, {}, "Simulated - observed (m)", note, opt,
                       "Deposit thickness residual", what);
}

RgbImage renderSpeedFields(const Raster& dem, const std::vector<SpeedField>& fields,
                           double maxSpeed, const FigureOptions& opt) {
    const std::string what = "Fig. 13 (speed field)";
    requireDem(dem, what);
    if (fields.empty()) throw Error(what + ": no fields to draw");
    if (!(maxSpeed > 0)) throw Error(what + ": the colour scale's maximum speed must be > 0 m/s");
    for (const auto& f : fields)
        if (f.speed.cols() == 0) throw Error(what + ": the field at " + timeLabel(f.time) + " is empty");
    const double interval = niceNumber(maxSpeed / 5.0);
    std::vector<double> levels;
    for (double l = interval; l < maxSpeed - 1e-9; l += interval) levels.push_back(l);
    // Cells of no flow (no particle, or one at rest) are left as relief.
    const double minShown = 0.01 * maxSpeed;
    std::vector<Raster> extended;
    for (const auto& f : fields) extended.push_back(extendPastEdge(f.speed, minShown, 2));
    std::vector<FieldPanel> panels;
    for (std::size_t k = 0; k < fields.size(); ++k)
        panels.push_back({timeLabel(fields[k].time), &fields[k].speed, &extended[k]});
    return fieldPanels(dem, panels, speedLut(maxSpeed), minShown, levels, "Speed (m/s)",
                       "Contours every " + formatNumber(interval) + " m/s\nNot coloured: under " +
                           formatNumber(minShown) + " m/s",
                       opt, "Flow speed", what);
}

RgbImage renderPartPositions(const Raster& dem, const std::vector<int>& part,
                             const std::vector<ParticleFrame>& frames, const FigureOptions& opt) {
    const std::string what = "Fig. 12 (part positions)";
    for (const auto& f : frames)
        if (f.position.size() != part.size())
            throw Error(what + ": " + std::to_string(part.size()) + " part ids but the frame at " +
                        timeLabel(f.time) + " has " + std::to_string(f.position.size()) +
                        " particles");
    const int height = opt.height;
    const int partCount = part.empty() ? 0 : std::max(0, *std::max_element(part.begin(), part.end()));
    return particlePanels(
        dem, frames, opt, "Positions of the sliding mass",
        [&](const ParticleFrame&, std::size_t k) { return partColour(part[k]); },
        [&](vtkRenderer* frame) {
            std::vector<std::pair<std::string, Rgb>> legend;
            for (int k = 1; k <= partCount; ++k) legend.push_back({"Part " + partName(opt, k), partColour(k)});
            addLegend(frame, legend, kSideStrip + 0.02, 0.85, fontPx(height, 22), height);
        },
        what);
}

RgbImage renderSpeedPanels(const Raster& dem, const std::vector<ParticleFrame>& frames,
                           double maxSpeed, const FigureOptions& opt) {
    const std::string what = "Fig. 13 (speed)";
    if (!(maxSpeed > 0)) throw Error(what + ": the colour scale's maximum speed must be > 0 m/s");
    for (const auto& f : frames)
        if (f.velocity.size() != f.position.size())
            throw Error(what + ": the frame at " + timeLabel(f.time) + " has no velocities");
    auto lut = speedLut(maxSpeed);
    const int height = opt.height;
    return particlePanels(
        dem, frames, opt, "Particle speed",
        [&](const ParticleFrame& f, std::size_t k) { return lutColour(lut, speedOf(f, k)); },
        [&](vtkRenderer* frame) {
            addScalarBar(frame, lut, "Speed (m/s)", kSideStrip + 0.03, 0.2, 0.12, 0.65,
                         fontPx(height, 20));
        },
        what);
}

RgbImage renderAnimationFrame(const Raster& dem, const ParticleFrame& frame, double maxSpeed,
                              const FigureOptions& opt) {
    const std::string what = "animation frame";
    if (!(maxSpeed > 0)) throw Error(what + ": the colour scale's maximum speed must be > 0 m/s");
    auto lut = speedLut(maxSpeed);
    const int height = opt.height;
    return particlePanels(
        dem, {frame}, opt, "Rock avalanche run",
        [&](const ParticleFrame& f, std::size_t k) { return lutColour(lut, speedOf(f, k)); },
        [&](vtkRenderer* fr) {
            addScalarBar(fr, lut, "Speed (m/s)", kSideStrip + 0.03, 0.2, 0.12, 0.65,
                         fontPx(height, 22));
        },
        what);
}

RgbImage renderTextSample(const std::string& text, int fontSize, int width, int height) {
    OffscreenContext ctx(width, height);
    auto ren = addRenderer(windowOf(ctx), 0, 0, 1, 1);
    addText(ren, text, 0.5, 0.5, fontSize, false, 1);
    return ctx.capture();
}

}  // namespace rockslide
