#include "render/detail/VtkFigure.hpp"

#include "terrain/SiteRelease.hpp"

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkColorTransferFunction.h>
#include <vtkContourFilter.h>
#include <vtkCoordinate.h>
#include <vtkFloatArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageActor.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkImageMapper3D.h>
#include <vtkImageProperty.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rockslide::detail {

vtkGenericOpenGLRenderWindow* windowOf(OffscreenContext& ctx) {
    return static_cast<vtkGenericOpenGLRenderWindow*>(ctx.vtkWindow());
}

Rgb partColour(int part) {
    static const Rgb palette[9] = {
        {0.84, 0.15, 0.16},  // red
        {0.17, 0.63, 0.17},  // green
        {0.58, 0.40, 0.74},  // purple
        {1.00, 0.50, 0.05},  // orange
        {0.12, 0.47, 0.71},  // blue
        {0.55, 0.34, 0.29},  // brown
        {0.89, 0.47, 0.76},  // pink
        {0.74, 0.74, 0.13},  // olive
        {0.09, 0.75, 0.81},  // cyan
    };
    if (part < 1) return {0.5, 0.5, 0.5};
    return palette[(part - 1) % 9];
}

std::string partName(const FigureOptions& opt, int part) { return sitePartName(opt.partNames, part); }

vtkSmartPointer<vtkImageActor> rasterImage(const Raster& grid,
                                           const std::vector<std::array<std::uint8_t, 3>>& rgb,
                                           double z) {
    vtkNew<vtkImageData> img;
    img->SetDimensions(grid.cols(), grid.rows(), 1);
    img->SetSpacing(grid.cellSize(), grid.cellSize(), 1);
    img->SetOrigin(grid.minX() + 0.5 * grid.cellSize(), grid.minY() + 0.5 * grid.cellSize(), z);
    img->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* p = static_cast<unsigned char*>(img->GetScalarPointer());
    // VTK's image rows run south to north; the raster's north to south.
    for (int r = 0; r < grid.rows(); ++r)
        for (int c = 0; c < grid.cols(); ++c) {
            const auto& v = rgb[static_cast<std::size_t>(r) * grid.cols() + c];
            unsigned char* d =
                p + (static_cast<std::size_t>(grid.rows() - 1 - r) * grid.cols() + c) * 3;
            d[0] = v[0];
            d[1] = v[1];
            d[2] = v[2];
        }
    auto actor = vtkSmartPointer<vtkImageActor>::New();
    actor->GetMapper()->SetInputData(img);
    actor->GetProperty()->SetColorWindow(255);
    actor->GetProperty()->SetColorLevel(127.5);
    actor->GetProperty()->SetInterpolationTypeToLinear();
    return actor;
}

std::vector<std::array<std::uint8_t, 3>> hillshadeColours(const std::vector<double>& shade) {
    std::vector<std::array<std::uint8_t, 3>> out(shade.size());
    for (std::size_t i = 0; i < shade.size(); ++i) {
        if (!std::isfinite(shade[i])) {
            out[i] = {255, 255, 255};
            continue;
        }
        // Light relief: the darkest slope stays mid grey so overlays remain readable.
        const auto v = static_cast<std::uint8_t>(std::lround(255.0 * (0.42 + 0.55 * shade[i])));
        out[i] = {v, v, v};
    }
    return out;
}

std::array<std::uint8_t, 3> blendOverRelief(const std::array<std::uint8_t, 3>& base,
                                            const Rgb& colour, double alpha) {
    // Multiply-style blend: the colour carries the relief's light and dark.
    const double relief = std::clamp(0.35 + 0.65 * (base[0] / 255.0), 0.0, 1.0);
    auto mix = [&](std::uint8_t b, double c) {
        const double v = (1 - alpha) * b / 255.0 + alpha * c * relief;
        return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0)));
    };
    return {mix(base[0], colour.r), mix(base[1], colour.g), mix(base[2], colour.b)};
}

vtkSmartPointer<vtkActor> contourLines(const Raster& field, const std::vector<double>& levels,
                                       double nanAs, double z, Rgb colour, double width,
                                       double opacity, const Raster* keepWhere) {
    vtkNew<vtkImageData> img;
    img->SetDimensions(field.cols(), field.rows(), 1);
    img->SetSpacing(field.cellSize(), field.cellSize(), 1);
    img->SetOrigin(field.minX() + 0.5 * field.cellSize(), field.minY() + 0.5 * field.cellSize(), z);
    vtkNew<vtkFloatArray> values;
    values->SetName("v");
    values->SetNumberOfTuples(static_cast<vtkIdType>(field.cols()) * field.rows());
    for (int r = 0; r < field.rows(); ++r)
        for (int c = 0; c < field.cols(); ++c) {
            const double v = field.at(c, r);
            values->SetValue(static_cast<vtkIdType>(field.rows() - 1 - r) * field.cols() + c,
                             static_cast<float>(std::isfinite(v) ? v : nanAs));
        }
    img->GetPointData()->SetScalars(values);
    vtkNew<vtkContourFilter> contour;
    contour->SetInputData(img);
    for (std::size_t i = 0; i < levels.size(); ++i) contour->SetValue(int(i), levels[i]);
    contour->Update();
    vtkNew<vtkPolyDataMapper> mapper;
    if (keepWhere) {
        // Keep each line segment whose midpoint lies over a cell of keepWhere > 0.
        vtkPolyData* all = contour->GetOutput();
        vtkNew<vtkCellArray> kept;
        vtkNew<vtkIdList> ids;
        all->GetLines()->InitTraversal();
        while (all->GetLines()->GetNextCell(ids)) {
            for (vtkIdType k = 0; k + 1 < ids->GetNumberOfIds(); ++k) {
                double a[3], b[3];
                all->GetPoint(ids->GetId(k), a);
                all->GetPoint(ids->GetId(k + 1), b);
                const double mx = 0.5 * (a[0] + b[0]), my = 0.5 * (a[1] + b[1]);
                if (!keepWhere->contains(mx, my)) continue;
                const int c = std::clamp(int((mx - keepWhere->originX()) / keepWhere->cellSize()), 0, keepWhere->cols() - 1);
                const int r = std::clamp(int((keepWhere->originY() - my) / keepWhere->cellSize()), 0, keepWhere->rows() - 1);
                if (!(keepWhere->at(c, r) > 0)) continue;
                const vtkIdType seg[2] = {ids->GetId(k), ids->GetId(k + 1)};
                kept->InsertNextCell(2, seg);
            }
        }
        vtkNew<vtkPolyData> pd;
        pd->SetPoints(all->GetPoints());
        pd->SetLines(kept);
        mapper->SetInputData(pd);
    } else {
        mapper->SetInputConnection(contour->GetOutputPort());
    }
    mapper->ScalarVisibilityOff();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(colour.r, colour.g, colour.b);
    actor->GetProperty()->SetLineWidth(static_cast<float>(width));
    actor->GetProperty()->SetOpacity(opacity);
    actor->GetProperty()->LightingOff();
    return actor;
}

void fitPlanCamera(vtkRenderer* ren, double minX, double maxX, double minY, double maxY,
                   double aspect, double margin) {
    auto* cam = ren->GetActiveCamera();
    const double cx = 0.5 * (minX + maxX), cy = 0.5 * (minY + maxY);
    cam->ParallelProjectionOn();
    cam->SetFocalPoint(cx, cy, 0);
    cam->SetPosition(cx, cy, 10000);
    cam->SetViewUp(0, 1, 0);
    const double half = std::max(0.5 * (maxY - minY), 0.5 * (maxX - minX) / aspect);
    cam->SetParallelScale(half * (1 + margin));
    cam->SetClippingRange(100, 20000);
}

std::string formatNumber(double value, int decimals) {
    if (decimals < 0) {
        const double a = std::abs(value);
        decimals = (a == 0 || a >= 10 || std::abs(a - std::round(a)) < 1e-9) ? 0 : (a >= 1 ? 1 : 2);
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
    return buf;
}

namespace {

vtkSmartPointer<vtkActor> colouredCells(vtkPoints* pts, vtkCellArray* polys, vtkCellArray* lines,
                                        vtkUnsignedCharArray* colours) {
    vtkNew<vtkPolyData> pd;
    pd->SetPoints(pts);
    if (polys) pd->SetPolys(polys);
    if (lines) pd->SetLines(lines);
    if (colours) pd->GetCellData()->SetScalars(colours);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(pd);
    if (colours) {
        mapper->SetColorModeToDirectScalars();
        mapper->SetScalarModeToUseCellData();
    } else {
        mapper->ScalarVisibilityOff();
    }
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->LightingOff();
    return actor;
}

}  // namespace

void addScaleBar(vtkRenderer* ren, double minX, double maxX, double minY, double maxY, double z,
                 int fontSize) {
    const double w = maxX - minX, h = maxY - minY;
    const double length = niceNumber(0.25 * w);
    const double x0 = minX + 0.05 * w, y0 = minY + 0.05 * h, bh = 0.012 * std::max(w, h);
    vtkNew<vtkPoints> pts;
    vtkNew<vtkCellArray> polys, lines;
    vtkNew<vtkUnsignedCharArray> colours;
    colours->SetNumberOfComponents(3);
    const int blocks = 4;
    for (int i = 0; i < blocks; ++i) {
        const double xa = x0 + length * i / blocks, xb = x0 + length * (i + 1) / blocks;
        const vtkIdType id = pts->GetNumberOfPoints();
        pts->InsertNextPoint(xa, y0, z);
        pts->InsertNextPoint(xb, y0, z);
        pts->InsertNextPoint(xb, y0 + bh, z);
        pts->InsertNextPoint(xa, y0 + bh, z);
        const vtkIdType q[4] = {id, id + 1, id + 2, id + 3};
        polys->InsertNextCell(4, q);
        const unsigned char v = (i % 2 == 0) ? 20 : 255;
        colours->InsertNextTuple3(v, v, v);
    }
    ren->AddActor(colouredCells(pts, polys, nullptr, colours));
    // Outline on top so the white blocks read against a light relief.
    vtkNew<vtkPoints> opts;
    opts->InsertNextPoint(x0, y0, z + 0.5);
    opts->InsertNextPoint(x0 + length, y0, z + 0.5);
    opts->InsertNextPoint(x0 + length, y0 + bh, z + 0.5);
    opts->InsertNextPoint(x0, y0 + bh, z + 0.5);
    const vtkIdType loop[5] = {0, 1, 2, 3, 0};
    lines->InsertNextCell(5, loop);
    auto outline = colouredCells(opts, nullptr, lines, nullptr);
    outline->GetProperty()->SetColor(0, 0, 0);
    outline->GetProperty()->SetLineWidth(1.5f);
    ren->AddActor(outline);
    const std::string label =
        length >= 1000 ? formatNumber(length / 1000.0) + " km" : formatNumber(length) + " m";
    addWorldText(ren, "0", x0, y0 + 2.2 * bh, z, fontSize, false, 1);
    addWorldText(ren, label, x0 + length, y0 + 2.2 * bh, z, fontSize, false, 1);
}

void addNorthArrow(vtkRenderer* ren, double minX, double maxX, double minY, double maxY, double z,
                   int fontSize) {
    const double w = maxX - minX, h = maxY - minY, s = 0.06 * std::min(w, h);
    const double cx = maxX - 0.06 * w, top = maxY - 0.12 * h;
    vtkNew<vtkPoints> pts;
    // Two half-arrows, black and white, the classic north arrow.
    pts->InsertNextPoint(cx, top, z);
    pts->InsertNextPoint(cx - 0.4 * s, top - s, z);
    pts->InsertNextPoint(cx, top - 0.75 * s, z);
    pts->InsertNextPoint(cx + 0.4 * s, top - s, z);
    vtkNew<vtkCellArray> polys;
    const vtkIdType left[3] = {0, 1, 2}, right[3] = {0, 2, 3};
    polys->InsertNextCell(3, left);
    polys->InsertNextCell(3, right);
    vtkNew<vtkUnsignedCharArray> colours;
    colours->SetNumberOfComponents(3);
    colours->InsertNextTuple3(20, 20, 20);
    colours->InsertNextTuple3(255, 255, 255);
    ren->AddActor(colouredCells(pts, polys, nullptr, colours));
    vtkNew<vtkPoints> opts;
    for (int i = 0; i < 4; ++i) {
        double p[3];
        pts->GetPoint(i, p);
        opts->InsertNextPoint(p[0], p[1], z + 0.5);
    }
    vtkNew<vtkCellArray> lines;
    const vtkIdType loop[5] = {0, 1, 2, 3, 0};
    lines->InsertNextCell(5, loop);
    auto outline = colouredCells(opts, nullptr, lines, nullptr);
    outline->GetProperty()->SetColor(0, 0, 0);
    outline->GetProperty()->SetLineWidth(1.2f);
    ren->AddActor(outline);
    addWorldText(ren, "N", cx, top + 0.35 * s, z, fontSize, true, 1);
}

namespace {
// Polygons in normalised viewport coordinates, one flat colour per cell (north arrow, legend boxes).
void addFlatPolygons2D(vtkRenderer* ren, vtkPoints* pts, vtkCellArray* polys, vtkUnsignedCharArray* colours) {
    vtkNew<vtkPolyData> pd;
    pd->SetPoints(pts);
    pd->SetPolys(polys);
    pd->GetCellData()->SetScalars(colours);
    vtkNew<vtkCoordinate> coord;
    coord->SetCoordinateSystemToNormalizedViewport();
    vtkNew<vtkPolyDataMapper2D> mapper;
    mapper->SetInputData(pd);
    mapper->SetTransformCoordinate(coord);
    mapper->SetColorModeToDirectScalars();
    mapper->SetScalarModeToUseCellData();
    vtkNew<vtkActor2D> actor;
    actor->SetMapper(mapper);
    ren->AddActor2D(actor);
}
}  // namespace

void addNorthArrow2d(vtkRenderer* ren, double angleRad, double nx, double ny, int sizePx,
                     int fontSize) {
    int* win = ren->GetRenderWindow()->GetSize();
    double* vp = ren->GetViewport();
    const double wpx = (vp[2] - vp[0]) * win[0], hpx = (vp[3] - vp[1]) * win[1];
    const double ux = std::cos(angleRad), uy = std::sin(angleRad);  // along the arrow, pixels
    const double vx = -uy, vy = ux;                                 // across it
    const double L = sizePx;
    // Pixel offsets from the centre -> normalised viewport coordinates.
    auto at = [&](double a, double c) {
        return std::array<double, 2>{nx + (a * ux + c * vx) * L / wpx,
                                     ny + (a * uy + c * vy) * L / hpx};
    };
    // A shaft and a head: unambiguous whichever way it turns.
    vtkNew<vtkPoints> pts;
    for (const auto& q : {at(0.5, 0), at(0.05, -0.2), at(0.05, 0.2), at(0.05, -0.05),
                          at(0.05, 0.05), at(-0.5, 0.05), at(-0.5, -0.05)})
        pts->InsertNextPoint(q[0], q[1], 0);
    vtkNew<vtkCellArray> polys;
    const vtkIdType head[3] = {0, 1, 2}, shaft[4] = {3, 4, 5, 6};
    polys->InsertNextCell(3, head);
    polys->InsertNextCell(4, shaft);
    vtkNew<vtkUnsignedCharArray> colours;
    colours->SetNumberOfComponents(3);
    colours->InsertNextTuple3(20, 20, 20);
    colours->InsertNextTuple3(20, 20, 20);
    addFlatPolygons2D(ren, pts, polys, colours);
    const auto label = at(0.5 + 0.9 * fontSize / L, 0);
    addText(ren, "N", label[0], label[1], fontSize, true, 1);
}

void styleText(vtkTextProperty* p, int fontSize, bool bold, Rgb colour) {
    p->SetFontFamilyToArial();
    p->SetFontSize(fontSize);
    p->SetBold(bold);
    p->SetItalic(false);
    p->SetShadow(false);
    p->SetColor(colour.r, colour.g, colour.b);
}

vtkSmartPointer<vtkTextActor> addText(vtkRenderer* ren, const std::string& text, double nx,
                                      double ny, int fontSize, bool bold, int justification,
                                      Rgb colour) {
    auto a = vtkSmartPointer<vtkTextActor>::New();
    a->SetInput(text.c_str());
    styleText(a->GetTextProperty(), fontSize, bold, colour);
    if (justification == 1)
        a->GetTextProperty()->SetJustificationToCentered();
    else if (justification == 2)
        a->GetTextProperty()->SetJustificationToRight();
    else
        a->GetTextProperty()->SetJustificationToLeft();
    a->GetTextProperty()->SetVerticalJustificationToCentered();
    a->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    a->GetPositionCoordinate()->SetValue(nx, ny);
    ren->AddActor2D(a);
    return a;
}

vtkSmartPointer<vtkTextActor> addWorldText(vtkRenderer* ren, const std::string& text, double x,
                                           double y, double z, int fontSize, bool bold,
                                           int justification, Rgb colour) {
    auto a = vtkSmartPointer<vtkTextActor>::New();
    a->SetInput(text.c_str());
    auto* p = a->GetTextProperty();
    styleText(p, fontSize, bold, colour);
    if (justification == 1)
        p->SetJustificationToCentered();
    else if (justification == 2)
        p->SetJustificationToRight();
    else
        p->SetJustificationToLeft();
    p->SetVerticalJustificationToCentered();
    p->SetBackgroundColor(1, 1, 1);
    p->SetBackgroundOpacity(0.65);
    a->GetPositionCoordinate()->SetCoordinateSystemToWorld();
    a->GetPositionCoordinate()->SetValue(x, y, z);
    ren->AddActor2D(a);
    return a;
}

void addLegend(vtkRenderer* ren, const std::vector<std::pair<std::string, Rgb>>& entries, double nx,
               double ny, int fontSize, int viewportHeightPx) {
    const double rowH = 1.6 * fontSize / double(std::max(1, viewportHeightPx));
    const double box = 0.9 * fontSize / double(std::max(1, viewportHeightPx));
    int* size = ren->GetRenderWindow() ? ren->GetRenderWindow()->GetSize() : nullptr;
    double* vp = ren->GetViewport();
    // Keep the boxes square in pixels.
    double aspect = 1;
    if (size) aspect = ((vp[3] - vp[1]) * size[1]) / std::max(1.0, (vp[2] - vp[0]) * size[0]);
    const double boxW = box * aspect;
    vtkNew<vtkPoints> pts;
    vtkNew<vtkCellArray> polys;
    vtkNew<vtkUnsignedCharArray> colours;
    colours->SetNumberOfComponents(3);
    for (std::size_t i = 0; i < entries.size(); ++i) {
        const double yc = ny - (i + 0.5) * rowH;
        const vtkIdType id = pts->GetNumberOfPoints();
        pts->InsertNextPoint(nx, yc - box / 2, 0);
        pts->InsertNextPoint(nx + boxW, yc - box / 2, 0);
        pts->InsertNextPoint(nx + boxW, yc + box / 2, 0);
        pts->InsertNextPoint(nx, yc + box / 2, 0);
        const vtkIdType q[4] = {id, id + 1, id + 2, id + 3};
        polys->InsertNextCell(4, q);
        const Rgb& c = entries[i].second;
        colours->InsertNextTuple3(255 * c.r, 255 * c.g, 255 * c.b);
        addText(ren, entries[i].first, nx + boxW * 1.6, yc, fontSize, false, 0);
    }
    addFlatPolygons2D(ren, pts, polys, colours);
}

namespace {

vtkSmartPointer<vtkLookupTable> lutFrom(const std::vector<std::array<double, 4>>& stops,
                                        double maxValue) {
    vtkNew<vtkColorTransferFunction> ctf;
    for (const auto& s : stops) ctf->AddRGBPoint(s[0], s[1], s[2], s[3]);
    auto lut = vtkSmartPointer<vtkLookupTable>::New();
    const int n = 256;
    lut->SetNumberOfTableValues(n);
    lut->SetTableRange(0, maxValue > 0 ? maxValue : 1);
    lut->Build();
    for (int i = 0; i < n; ++i) {
        double c[3];
        ctf->GetColor(double(i) / (n - 1), c);
        lut->SetTableValue(i, c[0], c[1], c[2], 1.0);
    }
    lut->SetNanColor(1, 1, 1, 0);
    lut->UseBelowRangeColorOff();
    lut->UseAboveRangeColorOff();
    return lut;
}

}  // namespace

vtkSmartPointer<vtkLookupTable> thicknessLut(double maxValue) {
    return lutFrom({{0.0, 1.0, 0.96, 0.62},
                    {0.25, 0.99, 0.77, 0.30},
                    {0.5, 0.96, 0.48, 0.16},
                    {0.75, 0.80, 0.15, 0.12},
                    {1.0, 0.45, 0.02, 0.10}},
                   maxValue);
}

vtkSmartPointer<vtkLookupTable> speedLut(double maxValue) {
    return lutFrom({{0.0, 0.19, 0.07, 0.55},
                    {0.15, 0.15, 0.40, 0.95},
                    {0.35, 0.10, 0.80, 0.85},
                    {0.5, 0.30, 0.85, 0.30},
                    {0.7, 0.98, 0.85, 0.15},
                    {0.85, 0.97, 0.45, 0.08},
                    {1.0, 0.70, 0.02, 0.02}},
                   maxValue);
}

vtkSmartPointer<vtkLookupTable> divergingLut(double maxAbs) {
    auto lut = lutFrom({{0.0, 0.13, 0.30, 0.65},
                        {0.25, 0.45, 0.65, 0.90},
                        {0.5, 0.97, 0.97, 0.97},
                        {0.75, 0.95, 0.55, 0.40},
                        {1.0, 0.70, 0.08, 0.12}},
                       1.0);
    const double a = maxAbs > 0 ? maxAbs : 1.0;
    lut->SetTableRange(-a, a);
    return lut;
}

Rgb lutColour(vtkLookupTable* lut, double value) {
    double c[3];
    double* range = lut->GetTableRange();
    lut->GetColor(std::clamp(value, range[0], range[1]), c);
    return {c[0], c[1], c[2]};
}

vtkSmartPointer<vtkScalarBarActor> addScalarBar(vtkRenderer* ren, vtkLookupTable* lut,
                                                const std::string& title, double nx, double ny,
                                                double nw, double nh, int fontSize) {
    auto bar = vtkSmartPointer<vtkScalarBarActor>::New();
    bar->SetLookupTable(lut);
    bar->SetTitle(title.c_str());
    // Labels on round steps: the range [0, max] split into 4..7 equal steps of 1, 2, 2.5 or 5
    // times a power of ten.
    double* range = lut->GetTableRange();
    const double top = range[1] - range[0];
    int labels = 6;
    double step = top / 5;
    bool found = false;
    for (int k = -3; k <= 6 && !found; ++k)
        for (double c : {1.0, 2.0, 2.5, 5.0}) {
            const double st = c * std::pow(10.0, k), n = top / st;
            if (std::abs(n - std::round(n)) < 1e-6 && n >= 3.5 && n <= 7.5) {
                labels = int(std::lround(n)) + 1;
                step = st;
                found = true;
                break;
            }
        }
    bar->SetNumberOfLabels(labels);
    const int decimals = step >= 1 ? 0 : (step >= 0.1 ? 1 : 2);
    const std::string format = "%." + std::to_string(decimals) + "f";
    bar->SetLabelFormat(format.c_str());
    bar->SetOrientationToVertical();
    bar->SetUnconstrainedFontSize(true);
    bar->SetBarRatio(0.25);
    bar->SetVerticalTitleSeparation(fontSize / 2);
    bar->SetTextPad(4);
    bar->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    bar->GetPositionCoordinate()->SetValue(nx, ny);
    bar->SetWidth(nw);
    bar->SetHeight(nh);
    styleText(bar->GetTitleTextProperty(), fontSize, true);
    styleText(bar->GetLabelTextProperty(), static_cast<int>(fontSize * 0.9), false);
    bar->GetTitleTextProperty()->SetJustificationToLeft();
    ren->AddActor2D(bar);
    return bar;
}

vtkSmartPointer<vtkActor> pointCloud(const std::vector<std::array<double, 3>>& xyz,
                                     const std::vector<Rgb>& colours, double pointSizePx) {
    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToDouble();
    pts->SetNumberOfPoints(static_cast<vtkIdType>(xyz.size()));
    vtkNew<vtkCellArray> verts;
    vtkNew<vtkUnsignedCharArray> cols;
    cols->SetNumberOfComponents(3);
    cols->SetNumberOfTuples(static_cast<vtkIdType>(xyz.size()));
    for (std::size_t i = 0; i < xyz.size(); ++i) {
        pts->SetPoint(static_cast<vtkIdType>(i), xyz[i].data());
        const vtkIdType id = static_cast<vtkIdType>(i);
        verts->InsertNextCell(1, &id);
        const Rgb& c = colours[i];
        cols->SetTuple3(id, std::lround(255 * c.r), std::lround(255 * c.g), std::lround(255 * c.b));
    }
    vtkNew<vtkPolyData> pd;
    pd->SetPoints(pts);
    pd->SetVerts(verts);
    pd->GetPointData()->SetScalars(cols);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(pd);
    mapper->SetColorModeToDirectScalars();
    mapper->SetScalarModeToUsePointData();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetPointSize(static_cast<float>(pointSizePx));
    actor->GetProperty()->SetRenderPointsAsSpheres(true);
    // Flat colour: shading would darken small sprites until the colour scale cannot be read.
    actor->GetProperty()->SetAmbient(1.0);
    actor->GetProperty()->SetDiffuse(0.0);
    actor->GetProperty()->SetSpecular(0.0);
    return actor;
}

vtkSmartPointer<vtkRenderer> addRenderer(vtkGenericOpenGLRenderWindow* win, double x0, double y0,
                                         double x1, double y1) {
    auto ren = vtkSmartPointer<vtkRenderer>::New();
    ren->SetViewport(x0, y0, x1, y1);
    ren->SetBackground(1, 1, 1);
    win->AddRenderer(ren);
    return ren;
}

std::vector<std::array<double, 4>> panelGrid(int n, int cols, double x0, double y0, double x1,
                                             double y1) {
    cols = std::max(1, std::min(cols, n));
    const int rows = (n + cols - 1) / cols;
    const double w = (x1 - x0) / cols, h = (y1 - y0) / rows;
    std::vector<std::array<double, 4>> out;
    for (int i = 0; i < n; ++i) {
        const int c = i % cols, r = i / cols;
        out.push_back({x0 + c * w, y1 - (r + 1) * h, x0 + (c + 1) * w, y1 - r * h});
    }
    return out;
}

int fontPx(int figureHeight, double sizeAt1200) {
    return std::max(8, static_cast<int>(std::lround(sizeAt1200 * figureHeight / 1200.0)));
}

Extent rasterExtent(const Raster& r) {
    return {r.minX(), r.maxX(), r.minY(), r.maxY()};
}

}  // namespace rockslide::detail
