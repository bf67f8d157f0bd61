#pragma once
// Internal helpers for the figure builders (VTK types allowed here; not a public header).
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <vtkSmartPointer.h>

#include "render/NiceNumbers.hpp"
#include "render/Figures.hpp"
#include "render/OffscreenContext.hpp"
#include "terrain/Raster.hpp"

class vtkActor;
class vtkActor2D;
class vtkGenericOpenGLRenderWindow;
class vtkImageActor;
class vtkLookupTable;
class vtkRenderer;
class vtkScalarBarActor;
class vtkTextActor;
class vtkTextProperty;

namespace rockslide::detail {

struct Rgb {
    double r = 0, g = 0, b = 0;
};

vtkGenericOpenGLRenderWindow* windowOf(OffscreenContext& ctx);

// Part colours of the paper's Fig. 12: I red, II green, III purple; parts 4.. from a palette of
// further distinct colours (repeating after nine parts).
Rgb partColour(int part);
// opt.partNames' name of the part (terrain/SiteRelease.hpp's sitePartName).
std::string partName(const FigureOptions& opt, int part);

// An RGB image actor covering the raster's cells in its own x/y frame, at height z.
vtkSmartPointer<vtkImageActor> rasterImage(const Raster& grid,
                                           const std::vector<std::array<std::uint8_t, 3>>& rgb,
                                           double z);

// The greyscale hillshade colours of terrain's illumination() (light grey relief; white where
// missing).
std::vector<std::array<std::uint8_t, 3>> hillshadeColours(const std::vector<double>& shade);

// Blends `colour` over the base colours with opacity `alpha`, keeping the relief visible.
std::array<std::uint8_t, 3> blendOverRelief(const std::array<std::uint8_t, 3>& base,
                                            const Rgb& colour, double alpha);

// Thin polylines of constant value of `field` (a raster's cells, NaN treated as `nanAs`). With
// `keepWhere`, only the pieces of line over its cells > 0 are drawn (a field with no value
// outside a region: contour a field extended past the region, keep the lines inside it).
vtkSmartPointer<vtkActor> contourLines(const Raster& field, const std::vector<double>& levels,
                                       double nanAs, double z, Rgb colour, double width,
                                       double opacity, const Raster* keepWhere = nullptr);

// Fits a north-up parallel camera looking down on [minX,maxX] x [minY,maxY] for a viewport of
// the given pixel aspect (width/height), with `margin` as a share of the extent.
void fitPlanCamera(vtkRenderer* ren, double minX, double maxX, double minY, double maxY,
                   double aspect, double margin);

std::string formatNumber(double value, int decimals = -1);

// Scale bar (alternating black/white blocks, "0" and "<L> m|km") in world coordinates near
// the bottom-left corner of the extent; north arrow near the top-right.
void addScaleBar(vtkRenderer* ren, double minX, double maxX, double minY, double maxY, double z,
                 int fontSize);
void addNorthArrow(vtkRenderer* ren, double minX, double maxX, double minY, double maxY, double z,
                   int fontSize);

// A north arrow drawn in the viewport at (nx, ny) (its centre), pointing along `angleRad`
// (screen radians, 0 = right, pi/2 = up), `sizePx` long: for perspective views.
void addNorthArrow2d(vtkRenderer* ren, double angleRad, double nx, double ny, int sizePx,
                     int fontSize);

void styleText(vtkTextProperty* p, int fontSize, bool bold, Rgb colour = {0, 0, 0});
// Text in normalised viewport coordinates of `ren`; justification 0 left, 1 centre, 2 right.
vtkSmartPointer<vtkTextActor> addText(vtkRenderer* ren, const std::string& text, double nx,
                                      double ny, int fontSize, bool bold, int justification = 0,
                                      Rgb colour = {0, 0, 0});
// Text at a world position (with a white halo-less frame for legibility).
vtkSmartPointer<vtkTextActor> addWorldText(vtkRenderer* ren, const std::string& text, double x,
                                           double y, double z, int fontSize, bool bold,
                                           int justification = 1, Rgb colour = {0, 0, 0});

// A legend of coloured boxes with labels, top-left corner at (nx, ny) in the viewport.
void addLegend(vtkRenderer* ren, const std::vector<std::pair<std::string, Rgb>>& entries, double nx,
               double ny, int fontSize, int viewportHeightPx);

// Sequential deposit-thickness colours (pale yellow -> orange -> dark red), 0..maxValue.
vtkSmartPointer<vtkLookupTable> thicknessLut(double maxValue);
// Speed colours (blue -> cyan -> green -> yellow -> red, as the paper's contours), 0..maxValue.
vtkSmartPointer<vtkLookupTable> speedLut(double maxValue);
// Diverging colours (blue -> white -> red) over -maxAbs .. +maxAbs.
vtkSmartPointer<vtkLookupTable> divergingLut(double maxAbs);
Rgb lutColour(vtkLookupTable* lut, double value);

vtkSmartPointer<vtkScalarBarActor> addScalarBar(vtkRenderer* ren, vtkLookupTable* lut,
                                                const std::string& title, double nx, double ny,
                                                double nw, double nh, int fontSize);

// Points as screen-space spheres, one RGB colour each.
vtkSmartPointer<vtkActor> pointCloud(const std::vector<std::array<double, 3>>& xyz,
                                     const std::vector<Rgb>& colours, double pointSizePx);

// A white renderer over the viewport (x0, y0, x1, y1).
vtkSmartPointer<vtkRenderer> addRenderer(vtkGenericOpenGLRenderWindow* win, double x0, double y0,
                                         double x1, double y1);

// Panel viewports: `n` panels in `cols` columns inside (x0,y0,x1,y1), reading order top-left first.
std::vector<std::array<double, 4>> panelGrid(int n, int cols, double x0, double y0, double x1,
                                             double y1);

// Font size in points scaled with the figure's height (the base is for 1200 px).
int fontPx(int figureHeight, double sizeAt1200);

// The DEM extent trimmed to where the data is interesting (non-NaN cells).
struct Extent {
    double minX, maxX, minY, maxY;
};
Extent rasterExtent(const Raster& r);

}  // namespace rockslide::detail
