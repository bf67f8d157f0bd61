#pragma once
// The paper's figures (Zhou et al., Wenjiagou), built off-screen from plain data. Every map is
// north-up in one metric frame shared by all inputs (the stage puts rasters, meshes and
// particles in the simulation's local frame), with a scale bar, a north arrow and a legend.
// Each builder returns the image; PNG writing and provenance are the caller's (writePng).
// Throws rockslide::Error on empty/inconsistent input or when the render comes out blank.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "render/RgbImage.hpp"
#include "terrain/Raster.hpp"
#include "terrain/TriMesh.hpp"

namespace rockslide {

struct FigureOptions {
    int width = 1600;  // pixels
    int height = 1200;
    std::string title;  // empty: the figure's default title
    // Names of the source parts 1..P in legends and titles (site.json's release.parts); empty:
    // I, II, III for 1..3, else the number.
    std::vector<std::string> partNames;
};

struct ProfileTrack {
    std::string name;  // "I-I'": the label at the start is the part before '-', at the end after it
    double fromX = 0, fromY = 0, toX = 0, toY = 0;  // m
};

// One swept value: its label ("friction 0.2") and its deposit thickness (m, 0 or NaN = none).
struct DepositVariant {
    std::string label;
    Raster thickness;
};

// One cross-section: distance along the line (m), pre-event surface (m) and, per variant,
// the post-event surface (m). NaN samples (off the DEM) are left out of the lines.
struct ProfilePanel {
    std::string name;
    std::vector<double> distance;
    std::vector<double> pre;
    std::vector<std::vector<double>> post;  // one per variant, each the length of `distance`
};

// Particles at one time: positions (m) and velocities (m/s), one per particle.
struct ParticleFrame {
    double time = 0;  // s
    std::vector<Eigen::Vector3d> position;
    std::vector<Eigen::Vector3d> velocity;
};

// Monitor velocities: time (T), part of each monitor (M, 1..P), velocity T x M x 3 (m/s).
struct MonitorSeries {
    std::vector<double> time;
    std::vector<int> part;
    std::vector<double> velocity;
    std::string frameNote;  // what X, Y, Z mean, shown under the title (empty: nothing)
};

// Broken parallel bonds against time: total (T) and, optionally, by part (T x P).
struct BondSeries {
    std::vector<double> time;
    std::vector<double> broken;
    std::vector<double> brokenByPart;
    double totalBonds = 0;  // for the percentage axis note; 0 = unknown
};

// Fig. 5: source parts 1..P (I/II/III red/green/purple, then detail/VtkFigure's palette), the profile lines and the travel path
// (crown -> deposit; may be empty) over a hillshade. `parts` holds the part id per cell
// (0 = none) on any grid covering the DEM.
RgbImage renderSourcePartsMap(const Raster& dem, const Raster& parts,
                              const std::vector<ProfileTrack>& profiles,
                              const std::vector<std::array<double, 2>>& path,
                              const FigureOptions& opt);

// Fig. 6/8/10 (plan): one panel per variant, deposit thickness over the hillshade with
// thickness contours every `contourInterval` m (0 = chosen from the thickest deposit).
RgbImage renderDepositMaps(const Raster& dem, const std::vector<DepositVariant>& variants,
                           double contourInterval, const FigureOptions& opt);

// Friction that varies in space: the wall friction coefficient applied (simulate's
// friction_applied.tif, any grid covering the DEM) over the hillshade, on a colour scale from
// its lowest to its highest value, with contours between.
RgbImage renderFrictionMap(const Raster& dem, const Raster& friction, const FigureOptions& opt);

// Basal entrainment: the depth eroded from the bed (simulate's erosion_depth.tif) over the
// hillshade, with its total volume in the note; cells under 1 cm are left as relief.
RgbImage renderErosionDepth(const Raster& dem, const Raster& depth, const FigureOptions& opt);

// Fig. 6/8/10 (3-D): one panel per variant, the shaded terrain mesh with the deposit
// thickness draped on it, seen from azimuth `viewAzimuthDeg` (where the camera stands,
// clockwise from north) and `viewElevationDeg` above the horizon.
RgbImage renderDeposit3d(const TriMesh& terrain, const std::vector<DepositVariant>& variants,
                         double viewAzimuthDeg, double viewElevationDeg, const FigureOptions& opt);

// Fig. 7/9/11: one panel per profile line, pre-event surface and one line per variant.
RgbImage renderProfiles(const std::vector<ProfilePanel>& panels,
                        const std::vector<std::string>& variantLabels, const FigureOptions& opt);

// Fig. 12: positions of the parts 1..P (I/II/III red/green/purple) at each frame's time, one panel each.
RgbImage renderPartPositions(const Raster& dem, const std::vector<int>& part,
                             const std::vector<ParticleFrame>& frames, const FigureOptions& opt);

// A gridded flow speed at one time (m/s; 0 = no flow), e.g. analyse's velocity_fields.h5.
struct SpeedField {
    double time = 0;  // s
    Raster speed;
};

// Fig. 13 from gridded fields: speed coloured on one fixed scale 0..maxSpeed (m/s) over the
// hillshade with speed contour lines, one panel per time; colour bar, scale bar, north arrow.
RgbImage renderSpeedFields(const Raster& dem, const std::vector<SpeedField>& fields,
                           double maxSpeed, const FigureOptions& opt);

// Fig. 13 without gridded fields: particles coloured by speed on one fixed scale 0..maxSpeed
// (m/s), one panel per frame.
RgbImage renderSpeedPanels(const Raster& dem, const std::vector<ParticleFrame>& frames,
                           double maxSpeed, const FigureOptions& opt);

// Fig. 14: monitor velocity X/Y/Z against time, one row per part, one column per component.
RgbImage renderMonitorVelocity(const MonitorSeries& series, const FigureOptions& opt);

// Fig. 15: broken parallel bonds against time (total and by part when given).
RgbImage renderBrokenBonds(const BondSeries& series, const FigureOptions& opt);

// One animation frame: plan view, particles coloured by speed (0..maxSpeed m/s), time label.
RgbImage renderAnimationFrame(const Raster& dem, const ParticleFrame& frame, double maxSpeed,
                              const FigureOptions& opt);

// The diagnosis (docs/diagnosis.md): simulated minus observed deposit thickness (m) before and
// after the named candidate, side by side over the hillshade on a diverging scale (blue: the
// simulation has too little, red: too much; |r| under 5 % of the scale not coloured). `after`
// may be empty (one panel). Labels name the panels.
RgbImage renderResidualMaps(const Raster& dem, const Raster& before, const Raster& after,
                            const std::string& beforeLabel, const std::string& afterLabel, const FigureOptions& opt);

// The diagnosis's mass along the path: volume per chainage bin (m^3) against the bin's centre
// (m), observed (may be empty), the seed ensemble's mean with its +- 1 sd band, and the named
// candidate's mean after the fit (may be empty).
struct AlongPathSeries {
    std::vector<double> chainage;  // bin centres, m
    std::vector<double> observed, baseMean, baseSigma, after;
    std::string afterLabel;
};
RgbImage renderMassAlongPath(const AlongPathSeries& series, const FigureOptions& opt);

// The diagnosis's candidates: each one's Akaike weight and the fraction of the gap it closes,
// as bars, in the report's order.
struct CandidateBar {
    std::string name;
    double weight = 0, closed = 0;  // 0..1
};
RgbImage renderCandidateRanking(const std::vector<CandidateBar>& candidates, const FigureOptions& opt);

// A line of text on white, for checking that fonts render (FreeType through VTK).
RgbImage renderTextSample(const std::string& text, int fontSize, int width, int height);

}  // namespace rockslide
