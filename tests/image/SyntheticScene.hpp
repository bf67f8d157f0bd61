#pragma once
// A tiny synthetic site for the render tests, built in code (after PDAL's FauxReader): a
// 1 km x 0.7 km chute (a 31 deg source slope in the east, a channel running west into a gentle
// run-out), three source parts, six profile lines, a few hundred particles moving down the
// chute on a closed-form schedule, and synthetic monitor and bond series. Everything is
// deterministic so the rendered figures are byte-stable on one machine.
#include <algorithm>
#include <cmath>
#include <vector>

#include "render/Figures.hpp"
#include "terrain/Raster.hpp"
#include "terrain/TriMesh.hpp"

namespace rockslide {

namespace synthetic {

constexpr double kCell = 10.0;
constexpr int kCols = 100, kRows = 70;

inline double chuteZ(double x, double y) {
    // Steep source slope east of x = 600 m, gentle run-out west of it, a parabolic channel
    // along y = 350 m deepening downslope, and low hummocks so the hillshade has texture.
    const double along = x > 600 ? 260.0 + (x - 600) * 0.6 : 260.0 - (600 - x) * 0.12;
    const double channel = 0.0022 * (y - 350) * (y - 350) * (0.6 + 0.4 * (1000 - x) / 1000);
    const double hummocks = 4.0 * std::sin(x / 37.0) * std::cos(y / 53.0);
    return along + channel + hummocks;
}

inline Raster dem() {
    Raster r(kCols, kRows, 0.0, kRows * kCell, kCell);
    for (int row = 0; row < kRows; ++row)
        for (int c = 0; c < kCols; ++c) r.at(c, row) = chuteZ(r.cellCenterX(c), r.cellCenterY(row));
    return r;
}

inline int partAt(double x, double y) {
    if (y < 260 || y > 440 || x < 740 || x > 950) return 0;
    return x < 810 ? 1 : (x < 880 ? 2 : 3);
}

inline Raster parts() {
    Raster r(kCols, kRows, 0.0, kRows * kCell, kCell);
    for (int row = 0; row < kRows; ++row)
        for (int c = 0; c < kCols; ++c) r.at(c, row) = partAt(r.cellCenterX(c), r.cellCenterY(row));
    return r;
}

inline std::vector<ProfileTrack> profiles() {
    const char* names[6] = {"I-I'", "II-II'", "III-III'", "IV-IV'", "V-V'", "VI-VI'"};
    std::vector<ProfileTrack> out;
    for (int i = 0; i < 6; ++i) {
        const double x = 680 - i * 100.0;
        out.push_back({names[i], x, 170, x, 530});
    }
    return out;
}

// The chute's thalweg from the crown (east) to the run-out (west), along the channel.
inline std::vector<std::array<double, 2>> path() {
    return {{945, 350}, {800, 352}, {600, 350}, {400, 345}, {250, 350}, {120, 352}};
}

// Deposit of variant i (0 = lowest friction, longest run-out): a mound in the run-out zone.
inline Raster thickness(int variant) {
    Raster r(kCols, kRows, 0.0, kRows * kCell, kCell);
    const double cx = 230 + 70.0 * variant, cy = 350, sx = 150 - 18.0 * variant,
                 sy = 90 - 8.0 * variant;
    const double peak = 9 + 3.0 * variant;
    for (int row = 0; row < kRows; ++row)
        for (int c = 0; c < kCols; ++c) {
            const double dx = (r.cellCenterX(c) - cx) / sx, dy = (r.cellCenterY(row) - cy) / sy;
            const double t = peak * std::exp(-0.5 * (dx * dx + dy * dy)) - 0.4;
            r.at(c, row) = t > 0 ? t : 0.0;
        }
    return r;
}

// Friction applied: 0.2, the channel floor (within 60 m of y = 350 m) west of x = 600 m 0.12.
inline Raster friction() {
    Raster r(kCols, kRows, 0.0, kRows * kCell, kCell);
    for (int row = 0; row < kRows; ++row)
        for (int c = 0; c < kCols; ++c)
            r.at(c, row) = (r.cellCenterX(c) < 600 && std::abs(r.cellCenterY(row) - 350) < 60) ? 0.12 : 0.2;
    return r;
}

// Depth eroded: deepest (6 m) on the channel floor below the source, thinning downslope.
inline Raster erosionDepth() {
    Raster r(kCols, kRows, 0.0, kRows * kCell, kCell);
    for (int row = 0; row < kRows; ++row)
        for (int c = 0; c < kCols; ++c) {
            const double x = r.cellCenterX(c), dy = (r.cellCenterY(row) - 350) / 40.0;
            if (x > 250 && x < 700) r.at(c, row) = 6.0 * (x - 250) / 450 * std::exp(-0.5 * dy * dy);
        }
    return r;
}

// A diagnosis's residual: the model's deposit (variant 1) minus the "observed" one (variant 2,
// farther), before; and after the fit, the variant-2 deposit scaled by 0.95 against it.
inline Raster residual(bool after) {
    const Raster obs = thickness(2), sim = thickness(after ? 2 : 1);
    Raster r = obs;
    for (std::size_t k = 0; k < r.data().size(); ++k)
        r.data()[k] = (after ? 0.95 : 1.0) * sim.data()[k] - obs.data()[k];
    return r;
}

// Mass along the path: three bell-shaped volume distributions along 0..900 m of chainage.
inline AlongPathSeries alongPath() {
    AlongPathSeries s;
    auto bell = [](double x, double mu, double sd, double v) { return v * std::exp(-0.5 * (x - mu) * (x - mu) / (sd * sd)); };
    for (double x = 10; x < 900; x += 20) {
        s.chainage.push_back(x);
        s.observed.push_back(bell(x, 620, 90, 9000));
        s.baseMean.push_back(bell(x, 480, 80, 10000));
        s.baseSigma.push_back(0.08 * bell(x, 480, 80, 10000) + 150);
        s.after.push_back(bell(x, 610, 85, 9200));
    }
    s.afterLabel = "after: velocity weakening";
    return s;
}

inline std::vector<CandidateBar> candidates() {
    return {{"velocity_weakening", 0.71, 0.93}, {"calibration", 0.26, 0.88}, {"friction_zone", 0.03, 0.61},
            {"entrainment", 0.0, 0.02}, {"none", 0.0, 0.0}};
}

inline std::vector<DepositVariant> variants(int n) {
    const char* labels[4] = {"friction 0.1", "friction 0.2", "friction 0.3", "friction 0.4"};
    std::vector<DepositVariant> out;
    for (int i = 0; i < n; ++i) out.push_back({labels[i], thickness(i)});
    return out;
}

inline TriMesh mesh() {
    TriMesh m;
    const int step = 2, nc = kCols / step + 1, nr = kRows / step + 1;
    for (int j = 0; j < nr; ++j)
        for (int i = 0; i < nc; ++i) {
            const double x = i * step * kCell, y = j * step * kCell;
            m.vertices.emplace_back(x, y, chuteZ(x, y));
        }
    for (int j = 0; j + 1 < nr; ++j)
        for (int i = 0; i + 1 < nc; ++i) {
            const int a = j * nc + i, b = a + 1, c = a + nc, d = c + 1;
            m.triangles.push_back({a, b, d});  // counter-clockwise from above
            m.triangles.push_back({a, d, c});
            m.surfaceIds.push_back(0);
            m.surfaceIds.push_back(0);
        }
    return m;
}

inline std::vector<ProfilePanel> profilePanels(int nVariants) {
    std::vector<ProfilePanel> out;
    const auto vs = variants(nVariants);
    for (const auto& p : profiles()) {
        ProfilePanel panel;
        panel.name = p.name;
        panel.post.resize(vs.size());
        const double len = std::hypot(p.toX - p.fromX, p.toY - p.fromY);
        for (double s = 0; s <= len + 1e-9; s += 5.0) {
            const double x = p.fromX + (p.toX - p.fromX) * s / len,
                         y = p.fromY + (p.toY - p.fromY) * s / len;
            panel.distance.push_back(s);
            panel.pre.push_back(chuteZ(x, y));
            for (std::size_t v = 0; v < vs.size(); ++v) {
                const auto& t = vs[v].thickness;
                const int c = std::clamp(int(x / kCell), 0, kCols - 1),
                          r = std::clamp(int((kRows * kCell - y) / kCell), 0, kRows - 1);
                panel.post[v].push_back(chuteZ(x, y) + t.at(c, r));
            }
        }
        out.push_back(std::move(panel));
    }
    return out;
}

// 336 particles on a 7 m lattice in the source, part by position.
struct Particles {
    std::vector<Eigen::Vector3d> start;
    std::vector<int> part;
};

inline Particles particles() {
    Particles p;
    for (double x = 745; x < 950; x += 9.5)
        for (double y = 265; y < 440; y += 11.5) {
            const int k = partAt(x, y);
            if (k == 0) continue;
            p.start.emplace_back(x, y, chuteZ(x, y) + 2.0);
            p.part.push_back(k);
        }
    return p;
}

// Distance travelled down the chute at time t: parts start 0, 3 and 6 s apart and slow down
// towards a run-out of 450..600 m, spreading as they go.
inline double travelled(int part, double t, double jitter) {
    const double start = 3.0 * (part - 1);
    if (t <= start) return 0;
    const double L = 600 - 60.0 * (part - 1) + 40 * jitter, tau = 18 + 4 * jitter;
    return L * (1 - std::exp(-(t - start) * (t - start) / (tau * tau)));
}

inline ParticleFrame frameAt(const Particles& p, double t) {
    ParticleFrame f;
    f.time = t;
    for (std::size_t i = 0; i < p.start.size(); ++i) {
        const double jitter = std::sin(12.9898 * double(i)) * 0.5 + 0.5;
        const double s = travelled(p.part[i], t, jitter);
        const double ds =
            (travelled(p.part[i], t + 0.05, jitter) - travelled(p.part[i], t - 0.05, jitter)) / 0.1;
        const double x = p.start[i].x() - s, y = 350 + (p.start[i].y() - 350) * (1 + s / 900.0);
        const double dydt = (p.start[i].y() - 350) * ds / 900.0;
        f.position.emplace_back(x, y, chuteZ(x, y) + 2.0);
        f.velocity.emplace_back(-ds, dydt, -0.3 * ds);
    }
    return f;
}

inline std::vector<ParticleFrame> paperFrames(const Particles& p) {
    std::vector<ParticleFrame> out;
    for (double t : {5.0, 10.0, 15.0, 30.0, 40.0, 70.0, 115.0}) out.push_back(frameAt(p, t));
    return out;
}

// Gridded speed of a frame on the DEM grid, as analyse's velocity_fields.h5 holds it: the mean
// speed of the particles within 25 m of each cell centre (0 where there are none).
inline SpeedField speedField(const ParticleFrame& f) {
    SpeedField out{f.time, dem().likeThis(0.0)};
    for (int r = 0; r < kRows; ++r)
        for (int c = 0; c < kCols; ++c) {
            const double x = out.speed.cellCenterX(c), y = out.speed.cellCenterY(r);
            double sum = 0;
            int n = 0;
            for (std::size_t i = 0; i < f.position.size(); ++i)
                if (std::hypot(f.position[i].x() - x, f.position[i].y() - y) < 25.0) {
                    sum += f.velocity[i].norm();
                    ++n;
                }
            out.speed.at(c, r) = n > 0 ? sum / n : 0.0;
        }
    return out;
}

inline std::vector<SpeedField> paperSpeedFields(const Particles& p) {
    std::vector<SpeedField> out;
    for (const auto& f : paperFrames(p)) out.push_back(speedField(f));
    return out;
}

inline MonitorSeries monitors() {
    MonitorSeries s;
    const Particles p = particles();
    // Every 22nd particle is a monitor.
    std::vector<std::size_t> ids;
    for (std::size_t i = 0; i < p.start.size(); i += 22) ids.push_back(i);
    for (auto i : ids) s.part.push_back(p.part[i]);
    for (double t = 0; t <= 120 + 1e-9; t += 0.5) {
        s.time.push_back(t);
        const ParticleFrame f = frameAt(p, t);
        for (auto i : ids)
            for (int c = 0; c < 3; ++c) s.velocity.push_back(f.velocity[i][c]);
    }
    return s;
}

inline BondSeries bonds() {
    BondSeries s;
    s.totalBonds = 1400;
    const double share[3] = {0.3, 0.45, 0.25};
    for (double t = 0; t <= 120 + 1e-9; t += 0.5) {
        s.time.push_back(t);
        double total = 0;
        for (int k = 0; k < 3; ++k) {
            const double start = 3.0 * k;
            const double b = t <= start ? 0 : share[k] * 1150 * (1 - std::exp(-(t - start) / 7.0));
            s.brokenByPart.push_back(std::floor(b));
            total += std::floor(b);
        }
        s.broken.push_back(total);
    }
    return s;
}

}  // namespace synthetic
}  // namespace rockslide
