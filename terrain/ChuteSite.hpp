#pragma once
// A tiny test site for fast regression and image tests: a planar chute (33 deg, dipping toward
// 270 deg) with a three-part source block, running out onto a gentle floor to the west. Same
// outputs as the Wenjiagou reconstruction (dem, thickness, parts, surface ids, path, profiles).
#include <array>

#include "terrain/SiteData.hpp"

namespace rockslide {

struct ChuteParams {
    double resolutionM = 10.0;
    double lengthM = 800.0, widthM = 300.0;       // x (east-west) by y
    double anchorLatDeg = 31.0 + 33.0 / 60.0 + 4.7 / 3600.0;  // domain centre
    double anchorLonDeg = 104.0 + 6.0 / 60.0 + 58.5 / 3600.0;
    int epsg = 32648;
    double chuteDeg = 33.0;
    double chuteFootX = 350.0;       // local x where the chute meets the floor
    double floorZ = 1000.0, floorGradient = 0.02;
    double channelHalfWidthM = 100.0, wallSlopeDeg = 25.0;
    double sourceTopX = 690.0, sourceLengthM = 90.0, sourceWidthM = 60.0;  // plan; 3 equal parts
    double sourceThicknessM = 12.0;  // normal to the chute
    double pathEndX = 100.0;
    std::array<double, 3> releaseTimesS{0.0, 5.0, 10.0};
    // The chute's parts start with the paper's Table 3 velocities (as Wenjiagou's) in a frame
    // whose +Y points down the chute (270 deg, the frame_y_azimuth_deg of its configs);
    // site.json stores them east/north/up.
    std::array<std::array<double, 3>, 3> initialVelocities{{{-0.15, 0.18, -0.18}, {-0.26, 0.22, -0.26}, {-0.36, 0.21, -0.31}}};
    double velocityFrameYAzimuthDeg = 270.0;
    std::array<int, 3> monitors{2, 2, 3};
    nlohmann::json toJson() const;
};

class ChuteSite {
public:
    explicit ChuteSite(ChuteParams params = {});
    const ChuteParams& params() const { return m_params; }
    SiteData generate() const;

private:
    ChuteParams m_params;
};

}  // namespace rockslide
