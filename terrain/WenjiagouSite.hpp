#pragma once
// The Wenjiagou reconstruction: a synthetic 30 m DEM honouring every number the study gives
// (docs/wenjiagou-site.md), since no copy of the real DEM exists here. Deterministic for
// a given parameter set (the seed only drives the background relief, away from the path).
//
// Construction (local frame x east, y north, origin at the domain's south-west corner): the
// surface is the lowest of several simple landforms, z = max(river level, min(B, U, C_i, R)):
//   B   the mountain mass: a cone-shaped ridge peaking at the Dingzi precipice (the domain's
//       maximum) behind the crown, elongated along the strike, with seeded relief;
//   U   the source slope: the 32 deg / 320 deg slip plane under and below the source, lateral
//       scarps, the back scarp above the crown, the Hanjia bench and the opposite mountainside;
//   C_i one carve per path leg from the Hanjia plane on: bed profile along the leg plus a
//       cross-section (flat bed, 30-50 m gully walls, terrace, valley sides);
//   R   the Mianyuan River valley, a N-S channel at 883 m at the western exit.
// The path legs follow the field reconstruction (Huang 2010): 320 deg down the slip plane for
// the source length plus 690 m to the Hanjia plane, 290 deg over the cliff, 230 deg for 730 m,
// 310 deg for 180 m, on to the exit (270 deg), 266 deg for 420 m into the deposit zone. The leg
// to the exit takes the length that makes the path 4170 m from the crown to the field toe (the
// end of the 266 deg leg, site.json "field_toe"); the polyline runs on past it across the river
// and up the opposite slope, so that a run-out beyond the field's is measured, not capped.
//
// Readings where the numbers do not fit together as stated:
//  - the source trapezoid has the stated plan widths (450 m at the head = the toe, NW; 1080 m at
//    the trailing edge = the crown, SE) and the length that makes the three parts (596,000 m^2)
//    tile it: 781 m in plan = 921 m along the 32 deg slip plane (960 m - 4 %);
//  - part I is at the toe (released first), III at the crown (it "creates the upper scarp");
//    the scarps are the part boundaries, placed between grid cells so each part's raster area
//    matches the paper within a cell;
//  - thickness 25-35 m is normal to the slip plane (vertical 29.5-41.3 m in the raster);
//    otherwise 596,000 m^2 could not hold 23-27.5 million m^3;
//  - the crown's DEM elevation (the slip plane at the rear edge) is 2260 m, the field toe is at
//    900 m on the Mianyuan's bank: drop 1360 m; the river surface is a flat 883 m channel;
//  - the anchor point 31 33'04.7"N 104 06'58.5"E is the domain's centre.
#include <array>

#include "terrain/SiteData.hpp"

namespace rockslide {

struct WenjiagouParams {
    double resolutionM = 30.0;
    double domainEastWestM = 5875.0, domainNorthSouthM = 3250.0;
    double anchorLatDeg = 31.0 + 33.0 / 60.0 + 4.7 / 3600.0;   // placed at the domain centre
    double anchorLonDeg = 104.0 + 6.0 / 60.0 + 58.5 / 3600.0;
    int epsg = 32648;
    // Source (local frame, m).
    double crownX = 4313.0, crownY = 1100.0, crownZ = 2260.0;  // DEM elevation at the crown
    double dipDeg = 32.0, dipAzimuthDeg = 320.0;
    double toeWidthM = 450.0, crownWidthM = 1080.0;             // trapezoid, plan widths
    std::array<double, 3> partAreasM2{172000.0, 269000.0, 155000.0};  // I (toe), II, III (crown)
    double thicknessMinM = 25.0, thicknessMaxM = 35.0;  // normal to the slip plane
    double thicknessTaperM = 40.0;                      // min at the outline -> max this far inside
    std::array<double, 3> releaseTimesS{0.0, 5.0, 10.0};
    // Table 3's initial velocities, in the paper's X/Y/Z (+Y at velocityFrameYAzimuthDeg, the
    // slip plane's dip direction, +X 90 deg clockwise from it, Z up); site.json stores them
    // east/north/up (terrain/PaperFrame.hpp).
    std::array<std::array<double, 3>, 3> initialVelocities{{{-0.15, 0.18, -0.18}, {-0.26, 0.22, -0.26}, {-0.36, 0.21, -0.31}}};
    double velocityFrameYAzimuthDeg = 320.0;
    std::array<int, 3> monitors{15, 16, 25};  // monitoring points per part (the paper's)
    // Slip plane, Hanjia bench, opposite mountainside, cliff.
    double slideToHanjiaM = 690.0;      // toe -> Hanjia plane, along the dip direction
    double slipPlaneBeyondToeM = 250.0;  // the exposed slip plane below the toe, then the bench
    double benchGradient = 0.03;
    double oppositeWallOffsetM = 130.0;  // Hanjia point -> foot of the opposite mountainside
    double oppositeWallSlopeDeg = 35.0;
    double cliffAzimuthDeg = 290.0;
    double benchRunM = 133.0, cliffRunM = 167.0;  // along 290 deg: bench to the cliff edge, cliff face
    double backScarpSlopeDeg = 45.0;
    double cliffNotchHalfWidthM = 60.0, cliffNotchWallSlope = 2.7;  // the notch the mass leaves the bench by
    // Valley legs.
    double leg3AzimuthDeg = 230.0, leg3LengthM = 730.0;
    double leg4AzimuthDeg = 310.0, leg4LengthM = 180.0;
    double leg5AzimuthDeg = 290.0;  // after the collision with the northern slope, on to the exit
    double leg6AzimuthDeg = 266.0, leg6LengthM = 420.0;
    double pathLengthM = 4170.0, pathDropM = 1360.0;
    double steepReachM = 400.0, steepGradient = 0.34;  // below the cliff (> 300 permil)
    double bedGradient = 0.165;                        // 150-180 permil
    double depositGradient = 0.05;
    double gullyDepthM = 40.0, gullyDepthAmplitudeM = 3.0, gullyDepthWavelengthM = 700.0;
    double bedHalfWidthM = 25.0, gullyWallWidthM = 50.0, terraceWidthM = 90.0, terraceSlope = 0.12;
    double valleySideSlopeDeg = 35.0;
    double depositGullyDepthM = 32.0, depositBedHalfWidthM = 25.0, depositTerraceWidthM = 200.0;
    // River and mountain mass.
    double riverX = 700.0, riverZ = 883.0, riverHalfWidthM = 60.0, riverBankSlopeDeg = 35.0;
    double peakZ = 2402.0, peakBehindCrownM = 300.0, backgroundSlope = 0.25, ridgeAnisotropy = 0.3;
    double reliefAmplitudeM = 50.0, reliefWavelengthM = 450.0;
    unsigned seed = 1;

    nlohmann::json toJson() const;
};

class WenjiagouSite {
public:
    explicit WenjiagouSite(WenjiagouParams params = {});
    const WenjiagouParams& params() const { return m_params; }
    // Builds the site; throws SimulationError-free ConfigError if the parameters cannot fit
    // the domain (e.g. a path that leaves it).
    SiteData generate() const;

private:
    WenjiagouParams m_params;
};

}  // namespace rockslide
