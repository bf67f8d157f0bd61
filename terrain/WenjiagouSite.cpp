#include "terrain/WenjiagouSite.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include <fmt/format.h>

#include "pipeline/Errors.hpp"
#include "terrain/PaperFrame.hpp"
#include "terrain/RasterIo.hpp"
#include "terrain/TerrainAnalysis.hpp"
#include "terrain/TriMesh.hpp"

namespace rockslide {
namespace {

constexpr double kRad = M_PI / 180.0;

Point2 add(const Point2& a, const Point2& b, double s = 1.0) { return {a[0] + s * b[0], a[1] + s * b[1]}; }
double dot(const Point2& a, const Point2& b) { return a[0] * b[0] + a[1] * b[1]; }

// Smooth value noise in [0, 1] on a square lattice; std::mt19937_64's output is fixed by the
// standard, so the relief is the same on every platform.
class ValueNoise {
public:
    ValueNoise(unsigned seed, int n) : m_n(n), m_v(static_cast<std::size_t>(n) * n) {
        std::mt19937_64 rng(seed);
        for (double& v : m_v) v = static_cast<double>(rng() >> 11) / static_cast<double>(1ull << 53);
    }
    double operator()(double x, double y) const {  // lattice units
        int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
        double fx = x - i, fy = y - j;
        auto s = [](double t) { return t * t * (3 - 2 * t); };
        auto v = [&](int a, int b) {
            a = ((a % m_n) + m_n) % m_n;
            b = ((b % m_n) + m_n) % m_n;
            return m_v[static_cast<std::size_t>(b) * m_n + a];
        };
        double top = v(i, j) + s(fx) * (v(i + 1, j) - v(i, j));
        double bot = v(i, j + 1) + s(fx) * (v(i + 1, j + 1) - v(i, j + 1));
        return top + s(fy) * (bot - top);
    }

private:
    int m_n;
    std::vector<double> m_v;
};

struct CrossSection {
    double bedHalfWidth, wallWidth, terraceWidth, terraceSlope, sideSlope;
    double depth0, depthAmplitude, depthWavelength;
    double depth(double s) const {
        return depth0 + (depthWavelength > 0 ? depthAmplitude * std::sin(2 * M_PI * s / depthWavelength) : 0.0);
    }
    // Height above the bed at distance d from the thalweg, at path station s.
    double height(double d, double s) const {
        double D = depth(s);
        if (d <= bedHalfWidth) return 0.0;
        d -= bedHalfWidth;
        if (d <= wallWidth) return D * d / wallWidth;
        d -= wallWidth;
        if (d <= terraceWidth) return D + terraceSlope * d;
        d -= terraceWidth;
        return D + terraceSlope * terraceWidth + sideSlope * d;
    }
};

struct Leg {
    Point2 a, b, dir, normal;
    double length, sStart;
    CrossSection cross;
    double headSlope, tailSlope;
    double leftCliffLength = 0, leftCliffSlope = 0;  // a cliff on the left bank near the head
};

// Piecewise-linear bed elevation against arc length.
struct BedProfile {
    std::vector<double> s, z;
    double operator()(double q) const {
        if (q <= s.front()) return z.front();
        if (q >= s.back()) return z.back();
        std::size_t i = static_cast<std::size_t>(std::upper_bound(s.begin(), s.end(), q) - s.begin()) - 1;
        double t = (q - s[i]) / (s[i + 1] - s[i]);
        return z[i] + t * (z[i + 1] - z[i]);
    }
};

}  // namespace

nlohmann::json WenjiagouParams::toJson() const {
    return {{"resolution_m", resolutionM},
            {"domain_m", {domainEastWestM, domainNorthSouthM}},
            {"anchor_lat_lon_deg", {anchorLatDeg, anchorLonDeg}},
            {"anchor", "domain centre"},
            {"epsg", epsg},
            {"crown_local", {crownX, crownY, crownZ}},
            {"dip_deg", dipDeg},
            {"dip_azimuth_deg", dipAzimuthDeg},
            {"toe_width_m", toeWidthM},
            {"crown_width_m", crownWidthM},
            {"part_areas_m2", {partAreasM2[0], partAreasM2[1], partAreasM2[2]}},
            {"thickness_normal_m", {thicknessMinM, thicknessMaxM}},
            {"slide_to_hanjia_m", slideToHanjiaM},
            {"cliff_azimuth_deg", cliffAzimuthDeg},
            {"legs_deg_m", {{cliffAzimuthDeg, benchRunM + cliffRunM}, {leg3AzimuthDeg, leg3LengthM}, {leg4AzimuthDeg, leg4LengthM},
                            {leg5AzimuthDeg, "rest"}, {leg6AzimuthDeg, leg6LengthM}}},
            {"path_length_m", pathLengthM},
            {"path_drop_m", pathDropM},
            {"bed_gradient", bedGradient},
            {"steep_gradient", steepGradient},
            {"gully_depth_m", gullyDepthM},
            {"river", {riverX, riverZ}},
            {"peak_z_m", peakZ},
            {"seed", seed}};
}

WenjiagouSite::WenjiagouSite(WenjiagouParams params) : m_params(std::move(params)) {}

SiteData WenjiagouSite::generate() const {
    const WenjiagouParams& p = m_params;
    if (p.resolutionM <= 0) throw ConfigError("", "terrain.site.resolution_m", "must be > 0");
    const int cols = static_cast<int>(std::lround(p.domainEastWestM / p.resolutionM));
    const int rows = static_cast<int>(std::lround(p.domainNorthSouthM / p.resolutionM));
    const double W = cols * p.resolutionM, Hh = rows * p.resolutionM;

    // Place the domain centre at the anchor, origin snapped to the cell grid.
    auto anchor = transformPoints({{p.anchorLonDeg, p.anchorLatDeg}}, 4326, p.epsg).front();
    const double originX = p.resolutionM * std::round((anchor[0] - W / 2) / p.resolutionM);
    const double originY = p.resolutionM * std::round((anchor[1] - Hh / 2) / p.resolutionM);

    // --- Source geometry (local frame).
    const Point2 eu = directionOfAzimuth(p.dipAzimuthDeg);         // down-dip
    const Point2 ev = directionOfAzimuth(p.dipAzimuthDeg + 90.0);  // along strike
    const Point2 crown{p.crownX, p.crownY};
    const double tanDip = std::tan(p.dipDeg * kRad);
    const double totalArea = p.partAreasM2[0] + p.partAreasM2[1] + p.partAreasM2[2];
    // Plan length so that the three parts tile the trapezoid exactly (widths are as given),
    // then calibrated on the grid: the length whose cell-centre footprint has the total area,
    // and the two scarps placed between cells so each part's raster area is its own (within a
    // cell). Measured areas of the raster are what the simulation sees.
    const double cellArea = p.resolutionM * p.resolutionM;
    std::vector<Point2> centres;  // cell centres in (u, v) around the source
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
            Point2 q{(c + 0.5) * p.resolutionM - crown[0], Hh - (r + 0.5) * p.resolutionM - crown[1]};
            double u = dot(q, eu), v = dot(q, ev);
            if (u >= -p.resolutionM && u <= 2 * p.crownWidthM && std::abs(v) <= p.crownWidthM) centres.push_back({u, v});
        }
    auto widthFor = [&](double u, double L) { return p.crownWidthM + (p.toeWidthM - p.crownWidthM) * u / L; };
    auto footprint = [&](double L) {
        std::vector<double> us;
        for (const auto& q : centres)
            if (q[0] >= 0 && q[0] <= L && std::abs(q[1]) <= 0.5 * widthFor(q[0], L)) us.push_back(q[0]);
        return us;
    };
    const double L0 = totalArea / (0.5 * (p.toeWidthM + p.crownWidthM));
    double Lp = L0, bestMiss = 1e300;
    for (double L = 0.97 * L0; L <= 1.03 * L0; L += 0.25) {
        double miss = std::abs(footprint(L).size() * cellArea - totalArea) + 1e-6 * std::abs(L - L0);
        if (miss < bestMiss) {
            bestMiss = miss;
            Lp = L;
        }
    }
    auto width = [&](double u) { return widthFor(u, Lp); };
    std::vector<double> us = footprint(Lp);
    std::sort(us.begin(), us.end(), std::greater<>());  // toe first
    const std::size_t n1 = static_cast<std::size_t>(std::lround(p.partAreasM2[0] / cellArea));
    const std::size_t n2 = n1 + static_cast<std::size_t>(std::lround(p.partAreasM2[1] / cellArea));
    if (us.size() < n2 + 1) throw ConfigError("", "terrain.site.resolution_m", "too coarse to resolve the three source parts");
    const double u1 = 0.5 * (us[n1 - 1] + us[n1]);  // I: [u1, Lp]
    const double u2 = 0.5 * (us[n2 - 1] + us[n2]);  // II: [u2, u1], III: [0, u2]
    const double edgeStep = p.thicknessMinM / std::cos(p.dipDeg * kRad);
    const double uBench = Lp + p.slipPlaneBeyondToeM;
    const double uHanjia = Lp + p.slideToHanjiaM;
    const double uWall = uHanjia + p.oppositeWallOffsetM;
    const double zBench0 = p.crownZ - tanDip * uBench;
    const double benchHalfWidth = 0.5 * p.toeWidthM + 0.5 * p.slipPlaneBeyondToeM;
    const double tanSide = std::tan(p.valleySideSlopeDeg * kRad);
    const double tanWall = std::tan(p.oppositeWallSlopeDeg * kRad);
    const double tanBack = std::tan(p.backScarpSlopeDeg * kRad);

    // --- Path vertices.
    const Point2 hanjia = add(crown, eu, uHanjia);
    const Point2 cliffBase = add(hanjia, directionOfAzimuth(p.cliffAzimuthDeg), p.benchRunM + p.cliffRunM);
    const Point2 bend3 = add(cliffBase, directionOfAzimuth(p.leg3AzimuthDeg), p.leg3LengthM);
    const Point2 bend4 = add(bend3, directionOfAzimuth(p.leg4AzimuthDeg), p.leg4LengthM);
    const double leg5 = p.pathLengthM - (uHanjia + p.benchRunM + p.cliffRunM + p.leg3LengthM + p.leg4LengthM + p.leg6LengthM);
    if (leg5 < 100) throw ConfigError("", "terrain.site", "the path legs leave less than 100 m for the leg to the exit");
    const Point2 exitPt = add(bend4, directionOfAzimuth(p.leg5AzimuthDeg), leg5);
    const Point2 endPt = add(exitPt, directionOfAzimuth(p.leg6AzimuthDeg), p.leg6LengthM);
    const Point2 d6 = directionOfAzimuth(p.leg6AzimuthDeg);
    const double leg7 = (endPt[0] - (p.riverX + p.riverHalfWidthM)) / -d6[0];  // on to the river floor
    if (leg7 < 30) throw ConfigError("", "terrain.site.river", "the deposit zone reaches the river; move the river west");
    const Point2 riverPt = add(endPt, d6, leg7);
    // The field reconstruction ends at endPt (the field toe, 4170 m from the crown). The path runs
    // on at 266 deg over the river floor, across the channel and up the opposite (right-bank)
    // slope to two cells from the domain's west edge, so nothing measured along it (the front
    // position, the run-out along the thalweg) can be capped at the polyline's end.
    const Point2 westFoot = add(endPt, d6, (endPt[0] - (p.riverX - p.riverHalfWidthM)) / -d6[0]);
    const Point2 oppositeEnd = add(endPt, d6, (endPt[0] - 2.0 * p.resolutionM) / -d6[0]);
    if (!(p.riverX - p.riverHalfWidthM > 2.0 * p.resolutionM))
        throw ConfigError("", "terrain.site.river", "the river's west bank lies outside the domain; move the river east");
    std::vector<Point2> pathLocal{crown, hanjia, cliffBase, bend3, bend4, exitPt, endPt, riverPt, westFoot, oppositeEnd};
    const int fieldToeVertex = 6;  // endPt
    for (const auto& q : pathLocal)
        if (q[0] < 0 || q[0] > W || q[1] < 0 || q[1] > Hh)
            throw ConfigError("", "terrain.site", fmt::format("the path leaves the domain at ({:.0f}, {:.0f})", q[0], q[1]),
                              "move the crown or shorten the legs");

    // --- Bed profile along the path (arc length from the crown).
    const double sH = uHanjia, sE = sH + p.benchRunM, sCB = sE + p.cliffRunM;
    const double sSteep = sCB + p.steepReachM;
    const double sEnd = p.pathLengthM, sExit = sEnd - p.leg6LengthM;
    const double zEnd = p.crownZ - p.pathDropM;
    const double zExit = zEnd + p.depositGradient * p.leg6LengthM;
    const double zSteep = zExit + p.bedGradient * (sExit - sSteep);
    const double zCB = zSteep + p.steepGradient * p.steepReachM;
    const double cos30 = std::cos((p.dipAzimuthDeg - p.cliffAzimuthDeg) * kRad);
    const double zH = zBench0 - p.benchGradient * (uHanjia - uBench);
    const double zE = zH - p.benchGradient * cos30 * p.benchRunM;
    if (!(zCB < zE - 50)) throw ConfigError("", "terrain.site", "the cliff below the Hanjia bench would be under 50 m high");
    BedProfile bed{{0.0, uBench, sH, sE, sCB, sSteep, sExit, sEnd, sEnd + leg7},
                   {p.crownZ, zBench0, zH, zE, zCB, zSteep, zExit, zEnd, p.riverZ}};

    CrossSection gully{p.bedHalfWidthM, p.gullyWallWidthM, p.terraceWidthM, p.terraceSlope, tanSide,
                       p.gullyDepthM, p.gullyDepthAmplitudeM, p.gullyDepthWavelengthM};
    CrossSection deposit{p.depositBedHalfWidthM, 40.0, p.depositTerraceWidthM, 0.06, 0.5, p.depositGullyDepthM, 0.0, 0.0};
    // Over the cliff the walls are steep so the opposite mountainside beside the notch stands.
    CrossSection notch{p.cliffNotchHalfWidthM, 1.0, 0.0, 0.0, p.cliffNotchWallSlope, p.cliffNotchWallSlope, 0.0, 0.0};
    std::vector<Point2> legPts{hanjia, cliffBase, bend3, bend4, exitPt, endPt, riverPt};
    std::vector<Leg> legs;
    double sAcc = sH;
    for (std::size_t i = 0; i + 1 < legPts.size(); ++i) {
        Leg l;
        l.a = legPts[i];
        l.b = legPts[i + 1];
        l.length = std::hypot(l.b[0] - l.a[0], l.b[1] - l.a[1]);
        l.dir = {(l.b[0] - l.a[0]) / l.length, (l.b[1] - l.a[1]) / l.length};
        l.normal = {-l.dir[1], l.dir[0]};
        l.sStart = sAcc;
        sAcc += l.length;
        l.cross = i >= 4 ? deposit : (i == 0 ? notch : gully);
        l.headSlope = (i == 1) ? 8.0 : tanSide;  // a steep head below the cliff keeps the bench
        if (i == 1) {
            // The reach below the cliff has the Hanjia bench on its left: that bank stays a cliff
            // for its first stretch, so the bench drops toward 290 deg, not into this reach.
            l.leftCliffLength = 150.0;
            l.leftCliffSlope = p.cliffNotchWallSlope;
        }
        l.tailSlope = tanSide;
        legs.push_back(l);
    }

    // Mountain mass: ridge along the strike through the Dingzi precipice behind the crown.
    Point2 peak = add(crown, eu, -p.peakBehindCrownM);
    peak = {p.resolutionM * (std::floor(peak[0] / p.resolutionM) + 0.5), p.resolutionM * (std::floor(peak[1] / p.resolutionM) + 0.5)};
    const int latticeN = 64;
    ValueNoise noise(p.seed, latticeN);
    auto background = [&](const Point2& q) {
        Point2 d{q[0] - peak[0], q[1] - peak[1]};
        double du = dot(d, eu), dv = dot(d, ev);
        double r = std::hypot(du, p.ridgeAnisotropy * dv);
        double w = std::clamp((r - 600.0) / 600.0, 0.0, 1.0);
        double n = 0.65 * noise(q[0] / p.reliefWavelengthM, q[1] / p.reliefWavelengthM) +
                   0.35 * noise(q[0] / (0.4 * p.reliefWavelengthM) + 17.0, q[1] / (0.4 * p.reliefWavelengthM) + 31.0);
        return p.peakZ - p.backgroundSlope * r - p.reliefAmplitudeM * n * w;
    };
    auto upper = [&](const Point2& q) {
        Point2 d{q[0] - crown[0], q[1] - crown[1]};
        double u = dot(d, eu), v = std::abs(dot(d, ev));
        double base, hw, step = 0;
        if (u < 0) {
            base = p.crownZ + edgeStep + tanBack * (-u);
            hw = 0.5 * p.crownWidthM;
        } else if (u <= Lp) {
            base = p.crownZ - tanDip * u;
            hw = 0.5 * width(u);
            step = edgeStep;
        } else if (u <= uBench) {
            base = p.crownZ - tanDip * u;
            hw = 0.5 * p.toeWidthM + 0.5 * (u - Lp);
            step = edgeStep * std::max(0.0, 1.0 - (u - Lp) / 100.0);
        } else {
            base = zBench0 - p.benchGradient * (u - uBench);
            hw = benchHalfWidth;
        }
        if (u > uWall) base += tanWall * (u - uWall);
        if (v > hw) base += step + tanSide * (v - hw);
        return base;
    };
    auto carve = [&](const Leg& l, const Point2& q, double& dist) {
        Point2 d{q[0] - l.a[0], q[1] - l.a[1]};
        double t = dot(d, l.dir);
        dist = std::abs(dot(d, l.normal));
        double tc = std::clamp(t, 0.0, l.length);
        double s = l.sStart + tc;
        double h = l.cross.height(dist, s);
        if (l.leftCliffLength > 0 && t < l.leftCliffLength && dot(d, l.normal) > 0) {
            double w = 1.0 - std::max(0.0, t) / l.leftCliffLength;
            h = std::max(h, w * l.leftCliffSlope * std::max(0.0, dist - l.cross.bedHalfWidth));
        }
        double z = bed(s) + h;
        if (t < 0) z += l.headSlope * (-t);
        if (t > l.length) z += l.tailSlope * (t - l.length);
        return z;
    };
    const double tanBank = std::tan(p.riverBankSlopeDeg * kRad);

    SiteData site;
    site.kind = "wenjiagou";
    site.epsg = p.epsg;
    const std::string wkt = wktFromEpsg(p.epsg);
    site.dem = Raster(cols, rows, originX, originY + Hh, p.resolutionM, 0.0);
    site.dem.setCrsWkt(wkt);
    site.dem.setEpsg(p.epsg);
    site.thickness = site.dem.likeThis(0.0);
    site.parts = site.dem.likeThis(0.0);
    site.surfaceClass = site.dem.likeThis(static_cast<double>(SurfaceId::Other));

    // Trapezoid outline (local), for the thickness taper.
    auto uvToXy = [&](double u, double v) { return add(add(crown, eu, u), ev, v); };
    std::vector<Point2> outline{uvToXy(0, -0.5 * p.crownWidthM), uvToXy(Lp, -0.5 * p.toeWidthM), uvToXy(Lp, 0.5 * p.toeWidthM),
                                uvToXy(0, 0.5 * p.crownWidthM)};
    auto distToOutline = [&](const Point2& q) {
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < outline.size(); ++i) {
            const Point2& a = outline[i];
            const Point2& b = outline[(i + 1) % outline.size()];
            Point2 ab{b[0] - a[0], b[1] - a[1]};
            double t = std::clamp(dot({q[0] - a[0], q[1] - a[1]}, ab) / dot(ab, ab), 0.0, 1.0);
            best = std::min(best, std::hypot(q[0] - a[0] - t * ab[0], q[1] - a[1] - t * ab[1]));
        }
        return best;
    };

    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            const Point2 q{(c + 0.5) * p.resolutionM, Hh - (r + 0.5) * p.resolutionM};
            double z = background(q);
            SurfaceId cls = SurfaceId::Other;
            double zu = upper(q);
            if (zu < z) {
                z = zu;
                cls = SurfaceId::SourceSlope;
            }
            for (std::size_t i = 0; i < legs.size(); ++i) {
                double dist;
                double zc = carve(legs[i], q, dist);
                if (zc < z) {
                    z = zc;
                    if (i >= 4)
                        cls = dist < 300 ? SurfaceId::DepositZone : SurfaceId::ValleySide;
                    else if (i == 0 && dot({q[0] - legs[0].a[0], q[1] - legs[0].a[1]}, legs[0].dir) < p.benchRunM)
                        cls = SurfaceId::SourceSlope;  // still on the Hanjia bench
                    else
                        cls = dist <= p.bedHalfWidthM + p.gullyWallWidthM ? SurfaceId::ValleyFloor : SurfaceId::ValleySide;
                }
            }
            double zr = p.riverZ + tanBank * std::max(0.0, std::abs(q[0] - p.riverX) - p.riverHalfWidthM);
            if (zr < z) {
                z = zr;
                cls = SurfaceId::RiverValley;
            }
            z = std::max(z, p.riverZ);
            site.dem.at(c, r) = z;

            Point2 d{q[0] - crown[0], q[1] - crown[1]};
            double u = dot(d, eu), v = dot(d, ev);
            if (u >= 0 && u <= Lp && std::abs(v) <= 0.5 * width(u)) {
                int part = u >= u1 ? 1 : (u >= u2 ? 2 : 3);
                site.parts.at(c, r) = part;
                double tn = p.thicknessMinM +
                            (p.thicknessMaxM - p.thicknessMinM) * std::min(1.0, distToOutline(q) / p.thicknessTaperM);
                site.thickness.at(c, r) = tn / std::cos(p.dipDeg * kRad);
                cls = SurfaceId::SlipSurface;
            }
            site.surfaceClass.at(c, r) = static_cast<double>(cls);
        }
    }

    // --- Outputs in CRS coordinates.
    auto toCrs = [&](const Point2& q) { return Point2{q[0] + originX, q[1] + originY}; };
    for (const auto& q : pathLocal) site.path.push_back(toCrs(q));
    site.fieldToeVertex = fieldToeVertex;
    site.crown = {toCrs(crown)[0], toCrs(crown)[1], p.crownZ};  // the slip surface at the rear edge
    const double uRange[4] = {0.0, u2, u1, Lp};
    const char* names[3] = {"I", "II", "III"};
    for (int part = 1; part <= 3; ++part) {
        // Part 1 (I) is at the toe: u in [u1, Lp]; part 3 (III) at the crown: [0, u2].
        double ua = uRange[3 - part], ub = uRange[4 - part];
        SourcePart sp;
        sp.id = part;
        sp.name = names[part - 1];
        sp.polygon = {toCrs(uvToXy(ua, -0.5 * width(ua))), toCrs(uvToXy(ub, -0.5 * width(ub))),
                      toCrs(uvToXy(ub, 0.5 * width(ub))), toCrs(uvToXy(ua, 0.5 * width(ua)))};
        if (polygonArea(sp.polygon) < 0) std::reverse(sp.polygon.begin(), sp.polygon.end());
        sp.polygonAreaM2 = polygonArea(sp.polygon);
        sp.releaseTimeS = p.releaseTimesS[part - 1];
        sp.monitors = p.monitors[part - 1];
        sp.initialVelocity = paperToEastNorthUp(p.initialVelocities[part - 1], p.velocityFrameYAzimuthDeg);
        site.sourceParts.push_back(sp);
    }
    measureSourceParts(site);

    // Six profile lines across the path, from the Hanjia plane to the exit, crown -> deposit: I
    // on the 290 deg leg below the Hanjia point, II and III on the 230 deg reach, IV on the short
    // 310 deg reach, V on the leg to the exit, VI just above the exit. Each is a true cross-section:
    // normal to the thalweg at its station, up to 400 m to either side. On a bent valley the
    // normals of two reaches meet on the inner side of a bend, so each half stops `clearance`
    // short of any other line (at its full 400 + 400 m) and of any other reach of the path: no two
    // lines cross, and none crosses the thalweg twice. The stations keep every half >= 200 m
    // (the shortest, I's and II's inner halves, are ~230 and ~290 m).
    Polyline path(site.path);
    const double stations[6] = {sH + 60.0, sCB + 130.0, sCB + 330.0, sCB + p.leg3LengthM + 0.5 * p.leg4LengthM,
                                sCB + p.leg3LengthM + p.leg4LengthM + 0.45 * leg5, sExit - 80.0};
    const char* pnames[6] = {"I-I'", "II-II'", "III-III'", "IV-IV'", "V-V'", "VI-VI'"};
    const double halfLength = 400.0, clearance = 60.0, minHalf = 200.0;
    // Distance along the ray o + t d (t > 0) to the segment [a, b]; infinity if it misses.
    auto rayHit = [](const Point2& o, const Point2& d, const Point2& a, const Point2& b) {
        const Point2 e{b[0] - a[0], b[1] - a[1]}, w{a[0] - o[0], a[1] - o[1]};
        const double den = d[0] * e[1] - d[1] * e[0];
        if (std::abs(den) < 1e-12) return std::numeric_limits<double>::infinity();
        const double t = (w[0] * e[1] - w[1] * e[0]) / den, u = (w[0] * d[1] - w[1] * d[0]) / den;
        return t > 1e-6 && u >= 0 && u <= 1 ? t : std::numeric_limits<double>::infinity();
    };
    std::array<Point2, 6> at, normal;
    for (int i = 0; i < 6; ++i) {
        const Point2 t = path.directionAt(stations[i]);
        at[i] = path.pointAt(stations[i]);
        normal[i] = {-t[1], t[0]};  // to the left of the flow
    }
    double halves[6][2];
    for (int i = 0; i < 6; ++i)
        for (int h = 0; h < 2; ++h) {
            const double sign = h == 0 ? 1.0 : -1.0;
            const Point2 d{sign * normal[i][0], sign * normal[i][1]};
            double len = halfLength;
            for (int j = 0; j < 6; ++j)
                if (j != i)
                    len = std::min(len, rayHit(at[i], d, add(at[j], normal[j], halfLength), add(at[j], normal[j], -halfLength)) - clearance);
            for (std::size_t k = 0; k + 1 < site.path.size(); ++k) {
                if (stations[i] >= path.segmentStart(k) && stations[i] <= path.segmentStart(k + 1)) continue;
                len = std::min(len, rayHit(at[i], d, site.path[k], site.path[k + 1]) - clearance);
            }
            if (len < minHalf)
                throw ConfigError("", "terrain.site",
                                  fmt::format("profile {} would be only {:.0f} m long on one side of the path", pnames[i], len),
                                  "move the profile stations away from the bends");
            halves[i][h] = len;
        }
    std::array<std::array<Point2, 2>, 6> lines;
    for (int i = 0; i < 6; ++i) lines[i] = {add(at[i], normal[i], halves[i][0]), add(at[i], normal[i], -halves[i][1])};
    for (int i = 0; i < 6; ++i) site.profiles.push_back({pnames[i], lines[i][0], lines[i][1]});

    site.parameters = p.toJson();
    site.parameters["derived"] = {{"source_plan_length_m", Lp},
                                  {"source_slope_length_m", Lp / std::cos(p.dipDeg * kRad)},
                                  {"part_boundaries_u_m", {u2, u1}},
                                  {"leg_to_exit_m", leg5},
                                  {"profile_stations_m", {stations[0], stations[1], stations[2], stations[3], stations[4], stations[5]}},
                                  {"profile_half_lengths_m", {{halves[0][0], halves[0][1]}, {halves[1][0], halves[1][1]}, {halves[2][0], halves[2][1]},
                                                              {halves[3][0], halves[3][1]}, {halves[4][0], halves[4][1]}, {halves[5][0], halves[5][1]}}},
                                  {"cliff_base_z_m", zCB},
                                  {"hanjia_z_m", zH},
                                  {"cliff_edge_z_m", zE},
                                  {"dingzi", {toCrs(peak)[0], toCrs(peak)[1]}},
                                  {"hanjia", {toCrs(hanjia)[0], toCrs(hanjia)[1]}},
                                  {"path_arc_lengths_m", {0.0, sH, sCB, sCB + p.leg3LengthM, sCB + p.leg3LengthM + p.leg4LengthM, sExit, sEnd}}};
    site.constraints = measureSiteBasics(site);
    PlaneFit fit = fitPlane(site.dem, site.parts);
    site.constraints["slip_plane_dip_deg"] = fit.dipDeg;
    site.constraints["slip_plane_dip_azimuth_deg"] = fit.dipAzimuthDeg;
    site.constraints["slip_plane_rms_m"] = fit.rmsResidualM;
    double tmin = 1e300, tmax = 0;
    for (std::size_t i = 0; i < site.parts.data().size(); ++i)
        if (site.parts.data()[i] > 0) {
            double tn = site.thickness.data()[i] * std::cos(fit.dipDeg * kRad);
            tmin = std::min(tmin, tn);
            tmax = std::max(tmax, tn);
        }
    site.constraints["source_normal_thickness_m"] = {tmin, tmax};
    return site;
}

}  // namespace rockslide
