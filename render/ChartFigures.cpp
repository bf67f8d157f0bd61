// Line-plot figures through VTK's charts (vtkContextView over the off-screen window):
// Fig. 7/9/11 (profiles), Fig. 14 (monitor velocities) and Fig. 15 (broken bonds).
#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartMatrix.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkStringArray.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkVector.h>

#include <algorithm>
#include <cmath>

#include "pipeline/Errors.hpp"
#include "render/Figures.hpp"
#include "render/ImageCompare.hpp"
#include "render/OffscreenContext.hpp"
#include "render/detail/VtkFigure.hpp"

namespace rockslide {

using namespace detail;

namespace {

struct LineStyle {
    Rgb colour;
    double width = 2.0;
    int penType = vtkPen::SOLID_LINE;
    double alpha = 1.0;
    bool inLegend = true;
};

// One line from (x, y) pairs, NaN pairs dropped (a chart line cannot carry gaps).
void addLine(vtkChartXY* chart, const std::vector<double>& x, const std::vector<double>& y,
             const std::string& label, const LineStyle& s) {
    vtkNew<vtkTable> table;
    vtkNew<vtkDoubleArray> cx, cy;
    cx->SetName("x");
    cy->SetName(label.c_str());
    for (std::size_t i = 0; i < x.size() && i < y.size(); ++i)
        if (std::isfinite(x[i]) && std::isfinite(y[i])) {
            cx->InsertNextValue(x[i]);
            cy->InsertNextValue(y[i]);
        }
    if (cx->GetNumberOfTuples() < 2) return;
    table->AddColumn(cx);
    table->AddColumn(cy);
    vtkPlot* line = chart->AddPlot(vtkChart::LINE);
    line->SetInputData(table, 0, 1);
    line->SetColor(static_cast<unsigned char>(std::lround(255 * s.colour.r)),
                   static_cast<unsigned char>(std::lround(255 * s.colour.g)),
                   static_cast<unsigned char>(std::lround(255 * s.colour.b)),
                   static_cast<unsigned char>(std::lround(255 * s.alpha)));
    line->SetWidth(static_cast<float>(s.width));
    line->GetPen()->SetLineType(s.penType);
    line->SetLabel(label);
    line->SetLegendVisibility(s.inLegend);
}

void styleAxis(vtkAxis* axis, const std::string& title, int fs) {
    axis->SetTitle(title);
    styleText(axis->GetTitleProperties(), fs, false);
    styleText(axis->GetLabelProperties(), static_cast<int>(fs * 0.85), false);
    axis->GetGridPen()->SetColor(225, 225, 225, 255);
}

void styleChart(vtkChartXY* chart, const std::string& title, int fs) {
    chart->SetTitle(title);
    styleText(chart->GetTitleProperties(), fs, true);
    chart->GetTitleProperties()->SetJustificationToCentered();
}

void fixRange(vtkAxis* axis, double lo, double hi) {
    if (!(hi > lo)) {
        lo -= 1;
        hi += 1;
    }
    axis->SetBehavior(vtkAxis::FIXED);
    axis->SetRange(lo, hi);
}

// A figure made of a chart matrix with a title over it.
struct ChartFigure {
    OffscreenContext ctx;
    vtkNew<vtkContextView> view;
    vtkNew<vtkChartMatrix> matrix;
    int cols, rows;

    ChartFigure(const FigureOptions& opt, int c, int r, const std::string& title,
                const std::string& subtitle = "")
        : ctx(opt.width, opt.height), cols(c), rows(r) {
        view->SetRenderWindow(windowOf(ctx));
        view->GetRenderer()->SetBackground(1, 1, 1);
        matrix->SetSize(vtkVector2i(cols, rows));
        const double s = opt.height / 1200.0;
        // The charts' axes sit on their rectangles; labels and titles need room outside them.
        matrix->SetBorders(int(150 * s), int(110 * s), int(50 * s), int(130 * s));
        matrix->SetGutter(vtkVector2f(float(170 * s), float((r > 2 ? 120 : 150) * s)));
        view->GetScene()->AddItem(matrix);
        // Title 40 px (at 1200 px) below the top edge; the subtitle under it.
        addText(view->GetRenderer(), title, 0.5, 1.0 - 40.0 / 1200.0, fontPx(opt.height, 30), true,
                1);
        if (!subtitle.empty())
            addText(view->GetRenderer(), subtitle, 0.5, 1.0 - 78.0 / 1200.0, fontPx(opt.height, 20),
                    false, 1);
    }
    // Reading order, top-left first.
    vtkChartXY* chart(int i) {
        const int c = i % cols, r = rows - 1 - i / cols;
        auto* ch = vtkChartXY::SafeDownCast(matrix->GetChart(vtkVector2i(c, r)));
        if (!ch) throw Error("chart figure: VTK gave no XY chart at panel " + std::to_string(i));
        return ch;
    }
    RgbImage capture(const std::string& what) {
        RgbImage img = ctx.capture();
        requireRendered(img, what);
        return img;
    }
};

void legendAt(vtkChartXY* chart, int fs, int vertical = vtkChartLegend::TOP) {
    chart->SetShowLegend(true);
    chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
    chart->GetLegend()->SetVerticalAlignment(vertical);
    styleText(chart->GetLegend()->GetLabelProperties(), fs, false);
    chart->GetLegend()->SetSymbolWidth(fs * 2);
}

// Colours for swept values: distinct, colour-blind-safe (Okabe & Ito 2008).
Rgb variantColour(std::size_t i) {
    static const Rgb c[] = {{0.0, 0.45, 0.70},  {0.84, 0.37, 0.0}, {0.0, 0.62, 0.45},
                            {0.80, 0.47, 0.65}, {0.90, 0.62, 0.0}, {0.34, 0.71, 0.91}};
    return c[i % 6];
}

}  // namespace

RgbImage renderProfiles(const std::vector<ProfilePanel>& panels,
                        const std::vector<std::string>& variantLabels, const FigureOptions& opt) {
    const std::string what = "profiles figure";
    if (panels.empty()) throw Error(what + ": no profile panels");
    for (const auto& p : panels) {
        if (p.distance.size() < 2 || p.pre.size() != p.distance.size())
            throw Error(what + ": profile " + p.name +
                        " needs matching distance and pre-event samples");
        if (p.post.size() != variantLabels.size())
            throw Error(what + ": profile " + p.name + " has " + std::to_string(p.post.size()) +
                        " post-event lines for " + std::to_string(variantLabels.size()) +
                        " variants");
        for (const auto& q : p.post)
            if (q.size() != p.distance.size())
                throw Error(what + ": profile " + p.name +
                            ": a post-event line has the wrong length");
    }
    const int n = int(panels.size());
    const int cols = n <= 3 ? n : (n <= 4 ? 2 : 3);
    const int rows = (n + cols - 1) / cols;
    ChartFigure fig(opt, cols, rows,
                    opt.title.empty() ? "Profiles: pre- and post-event surface" : opt.title);
    const int fs = fontPx(opt.height, 19);
    for (int i = 0; i < n; ++i) {
        const auto& p = panels[i];
        auto* chart = fig.chart(i);
        styleChart(chart, p.name, fontPx(opt.height, 22));
        // Post-event surfaces first, the pre-event surface drawn last on top as a dashed line.
        for (std::size_t v = 0; v < p.post.size(); ++v)
            addLine(chart, p.distance, p.post[v], variantLabels[v],
                    {variantColour(v), 2.5 * opt.height / 1200.0 + 0.5});
        addLine(chart, p.distance, p.pre, "pre-event",
                {{0, 0, 0}, 2.0 * opt.height / 1200.0 + 0.5, vtkPen::DASH_LINE});
        styleAxis(chart->GetAxis(vtkAxis::BOTTOM), "Distance along profile (m)", fs);
        styleAxis(chart->GetAxis(vtkAxis::LEFT), "Elevation (m)", fs);
        fixRange(chart->GetAxis(vtkAxis::BOTTOM), p.distance.front(), p.distance.back());
        if (i == 0) legendAt(chart, fontPx(opt.height, 17));
    }
    return fig.capture(what);
}

RgbImage renderMonitorVelocity(const MonitorSeries& s, const FigureOptions& opt) {
    const std::string what = "Fig. 14 (monitor velocity)";
    const std::size_t T = s.time.size(), M = s.part.size();
    if (T < 2 || M == 0) throw Error(what + ": needs at least 2 times and 1 monitor");
    if (s.velocity.size() != T * M * 3)
        throw Error(what + ": velocity has " + std::to_string(s.velocity.size()) +
                    " values, expected T*M*3 = " + std::to_string(T * M * 3));
    // One y-range per component, shared by the three parts, so the panels compare at a glance.
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (std::size_t t = 0; t < T; ++t)
        for (std::size_t m = 0; m < M; ++m)
            for (int c = 0; c < 3; ++c) {
                const double v = s.velocity[(t * M + m) * 3 + c];
                if (std::isfinite(v)) {
                    lo[c] = std::min(lo[c], v);
                    hi[c] = std::max(hi[c], v);
                }
            }
    // One row per part 1..P (P the largest part id of a monitor).
    const int partCount = std::max(1, *std::max_element(s.part.begin(), s.part.end()));
    ChartFigure fig(opt, 3, partCount, opt.title.empty() ? "Velocity of the monitoring points" : opt.title,
                    s.frameNote);
    const char* comp[3] = {"X", "Y", "Z"};
    const int fs = fontPx(opt.height, 18);
    for (int part = 1; part <= partCount; ++part) {
        std::vector<std::size_t> mons;
        for (std::size_t m = 0; m < M; ++m)
            if (s.part[m] == part) mons.push_back(m);
        for (int c = 0; c < 3; ++c) {
            auto* chart = fig.chart((part - 1) * 3 + c);
            styleChart(chart,
                       "Part " + partName(opt, part) + ": v" + std::string(1, char('x' + c)) + " (" +
                           std::to_string(mons.size()) + " points)",
                       fontPx(opt.height, 20));
            std::vector<double> mean(T, 0.0);
            for (std::size_t k = 0; k < mons.size(); ++k) {
                std::vector<double> y(T);
                for (std::size_t t = 0; t < T; ++t) {
                    y[t] = s.velocity[(t * M + mons[k]) * 3 + c];
                    mean[t] += y[t] / double(mons.size());
                }
                addLine(chart, s.time, y, "monitor points",
                        {partColour(part), 1.0, vtkPen::SOLID_LINE, 0.45, k == 0});
            }
            if (!mons.empty())
                addLine(chart, s.time, mean, "mean", {{0, 0, 0}, 2.2 * opt.height / 1200.0 + 0.4});
            styleAxis(chart->GetAxis(vtkAxis::BOTTOM), part == partCount ? "Time (s)" : "", fs);
            styleAxis(chart->GetAxis(vtkAxis::LEFT), std::string(comp[c]) + " velocity (m/s)", fs);
            fixRange(chart->GetAxis(vtkAxis::BOTTOM), s.time.front(), s.time.back());
            const double pad = 0.05 * (hi[c] - lo[c]);
            fixRange(chart->GetAxis(vtkAxis::LEFT), lo[c] - pad, hi[c] + pad);
            if (c == 0 && !mons.empty())
                legendAt(chart, fontPx(opt.height, 16), vtkChartLegend::BOTTOM);
        }
    }
    return fig.capture(what);
}

RgbImage renderBrokenBonds(const BondSeries& s, const FigureOptions& opt) {
    const std::string what = "Fig. 15 (broken bonds)";
    const std::size_t T = s.time.size();
    if (T < 2 || s.broken.size() != T)
        throw Error(what + ": needs matching time and broken-bond series (>= 2 samples)");
    const std::size_t P = s.brokenByPart.size() / T;
    if (!s.brokenByPart.empty() && (P == 0 || s.brokenByPart.size() != T * P))
        throw Error(what + ": broken bonds by part must hold T x P values (P parts)");
    std::string title = opt.title.empty() ? "Broken parallel bonds" : opt.title;
    if (s.totalBonds > 0 && opt.title.empty())
        title += " (of " + formatNumber(s.totalBonds, 0) + " bonds)";
    ChartFigure fig(opt, 1, 1, title);
    auto* chart = fig.chart(0);
    const int fs = fontPx(opt.height, 24);
    if (!s.brokenByPart.empty())
        for (std::size_t p = 0; p < P; ++p) {
            std::vector<double> y(T);
            for (std::size_t t = 0; t < T; ++t) y[t] = s.brokenByPart[t * P + p];
            const int id = static_cast<int>(p) + 1;
            addLine(chart, s.time, y, "Part " + partName(opt, id),
                    {partColour(id), 2.5 * opt.height / 1200.0 + 0.5});
        }
    // Dashed, so a part whose line coincides with the total (the only part moving) stays visible.
    addLine(chart, s.time, s.broken, "Total", {{0, 0, 0}, 3.0 * opt.height / 1200.0 + 0.5, vtkPen::DASH_LINE});
    styleAxis(chart->GetAxis(vtkAxis::BOTTOM), "Time (s)", fs);
    styleAxis(chart->GetAxis(vtkAxis::LEFT), "Number of broken bonds", fs);
    fixRange(chart->GetAxis(vtkAxis::BOTTOM), s.time.front(), s.time.back());
    double hi = 0;
    for (double v : s.broken)
        if (std::isfinite(v)) hi = std::max(hi, v);
    fixRange(chart->GetAxis(vtkAxis::LEFT), 0, hi > 0 ? hi * 1.05 : 1);
    chart->SetShowLegend(true);
    chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
    chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::CENTER);
    styleText(chart->GetLegend()->GetLabelProperties(), fontPx(opt.height, 22), false);
    chart->GetLegend()->SetSymbolWidth(fontPx(opt.height, 40));
    return fig.capture(what);
}

RgbImage renderMassAlongPath(const AlongPathSeries& s, const FigureOptions& opt) {
    const std::string what = "mass along the path";
    const std::size_t n = s.chainage.size();
    if (n < 2 || s.baseMean.size() != n || s.baseSigma.size() != n)
        throw Error(what + ": needs matching chainage, mean and sd series (>= 2 bins)");
    if ((!s.observed.empty() && s.observed.size() != n) || (!s.after.empty() && s.after.size() != n))
        throw Error(what + ": the observed and fitted series must match the bins");
    ChartFigure fig(opt, 1, 1, opt.title.empty() ? "Deposit volume along the path" : opt.title);
    auto* chart = fig.chart(0);
    const int fs = fontPx(opt.height, 24);
    const double w = opt.height / 1200.0;
    std::vector<double> lo(n), hi(n), base(n), obs(s.observed), after(s.after);
    double top = 0;
    for (std::size_t i = 0; i < n; ++i) {
        base[i] = s.baseMean[i] / 1e3;
        lo[i] = std::max(0.0, s.baseMean[i] - s.baseSigma[i]) / 1e3;
        hi[i] = (s.baseMean[i] + s.baseSigma[i]) / 1e3;
        top = std::max(top, hi[i]);
    }
    for (double& v : obs) top = std::max(top, v /= 1e3);
    for (double& v : after) top = std::max(top, v /= 1e3);
    const Rgb blue{0.15, 0.35, 0.75}, red{0.80, 0.15, 0.10};
    addLine(chart, s.chainage, hi, "model, mean +- 1 sd", {blue, 1.5 * w + 0.4, vtkPen::DASH_LINE});
    addLine(chart, s.chainage, lo, "", {blue, 1.5 * w + 0.4, vtkPen::DASH_LINE, 1.0, false});
    addLine(chart, s.chainage, base, "model before (seed ensemble mean)", {blue, 3.0 * w + 0.5});
    if (!after.empty()) addLine(chart, s.chainage, after, s.afterLabel, {red, 3.0 * w + 0.5});
    if (!obs.empty()) addLine(chart, s.chainage, obs, "observed", {{0, 0, 0}, 3.5 * w + 0.5});
    styleAxis(chart->GetAxis(vtkAxis::BOTTOM), "Chainage along the path (m)", fs);
    styleAxis(chart->GetAxis(vtkAxis::LEFT), "Deposit volume per bin (thousand m\xc2\xb3)", fs);
    fixRange(chart->GetAxis(vtkAxis::BOTTOM), s.chainage.front(), s.chainage.back());
    fixRange(chart->GetAxis(vtkAxis::LEFT), 0, top > 0 ? top * 1.05 : 1);
    legendAt(chart, fontPx(opt.height, 22));
    return fig.capture(what);
}

RgbImage renderCandidateRanking(const std::vector<CandidateBar>& cands, const FigureOptions& opt) {
    const std::string what = "candidate ranking";
    if (cands.empty()) throw Error(what + ": no candidates");
    ChartFigure fig(opt, 1, 1, opt.title.empty() ? "Candidates: weight and gap closed" : opt.title);
    auto* chart = fig.chart(0);
    const int fs = fontPx(opt.height, 24);
    vtkNew<vtkTable> table;
    vtkNew<vtkDoubleArray> x, weight, closed;
    x->SetName("candidate");
    weight->SetName("Akaike weight");
    closed->SetName("gap closed");
    vtkNew<vtkDoubleArray> ticks;
    vtkNew<vtkStringArray> labels;
    for (std::size_t i = 0; i < cands.size(); ++i) {
        x->InsertNextValue(static_cast<double>(i + 1));
        weight->InsertNextValue(std::clamp(cands[i].weight, 0.0, 1.0));
        closed->InsertNextValue(std::clamp(cands[i].closed, 0.0, 1.0));
        ticks->InsertNextValue(static_cast<double>(i + 1));
        labels->InsertNextValue(cands[i].name);
    }
    table->AddColumn(x);
    table->AddColumn(weight);
    table->AddColumn(closed);
    // Two bar plots on one x: the chart sets them side by side.
    const std::pair<int, Rgb> series[] = {{1, {0.15, 0.35, 0.75}}, {2, {0.85, 0.55, 0.10}}};
    for (const auto& [column, colour] : series) {
        vtkPlot* bars = chart->AddPlot(vtkChart::BAR);
        bars->SetInputData(table, 0, column);
        bars->SetColor(static_cast<unsigned char>(255 * colour.r), static_cast<unsigned char>(255 * colour.g),
                       static_cast<unsigned char>(255 * colour.b), 255);
        bars->SetLabel(column == 1 ? "Akaike weight" : "gap closed");
    }
    chart->SetBarWidthFraction(0.7f);
    styleAxis(chart->GetAxis(vtkAxis::BOTTOM), "", fs);
    styleAxis(chart->GetAxis(vtkAxis::LEFT), "Weight, fraction of the gap closed", fs);
    chart->GetAxis(vtkAxis::BOTTOM)->SetCustomTickPositions(ticks, labels);
    fixRange(chart->GetAxis(vtkAxis::BOTTOM), 0.4, cands.size() + 0.6);
    fixRange(chart->GetAxis(vtkAxis::LEFT), 0, 1.05);
    legendAt(chart, fontPx(opt.height, 22));
    return fig.capture(what);
}

}  // namespace rockslide
