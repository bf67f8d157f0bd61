#include "terrain/FlowPath.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>

namespace rockslide {

namespace {

constexpr int kDc[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDr[8] = {0, 1, 1, 1, 0, -1, -1, -1};

struct Cell {
    double z;
    int c, r;
    long long order;  // insertion order: ties pop first-in first-out, so the fill is deterministic
};
struct Higher {
    bool operator()(const Cell& a, const Cell& b) const { return a.z > b.z || (a.z == b.z && a.order > b.order); }
};

void simplify(const std::vector<Point2>& p, std::size_t a, std::size_t b, double tol, std::vector<bool>& keep) {
    if (b <= a + 1) return;
    const double dx = p[b][0] - p[a][0], dy = p[b][1] - p[a][1], len = std::hypot(dx, dy);
    double worst = -1;
    std::size_t at = a;
    for (std::size_t i = a + 1; i < b; ++i) {
        const double ex = p[i][0] - p[a][0], ey = p[i][1] - p[a][1];
        const double d = len > 0 ? std::abs(dx * ey - dy * ex) / len : std::hypot(ex, ey);
        if (d > worst) worst = d, at = i;
    }
    if (worst <= tol) return;
    keep[at] = true;
    simplify(p, a, at, tol, keep);
    simplify(p, at, b, tol, keep);
}

}  // namespace

Raster fillDepressions(const Raster& dem) {
    Raster z = dem;
    const int nc = dem.cols(), nr = dem.rows();
    std::vector<char> closed(static_cast<std::size_t>(nc) * nr, 0);
    auto idx = [nc](int c, int r) { return static_cast<std::size_t>(r) * nc + c; };
    std::priority_queue<Cell, std::vector<Cell>, Higher> open;
    std::queue<Cell> pit;
    long long order = 0;
    auto isNan = [&](int c, int r) { return std::isnan(z.at(c, r)); };
    for (int r = 0; r < nr; ++r)
        for (int c = 0; c < nc; ++c) {
            if (isNan(c, r)) {
                closed[idx(c, r)] = 1;
                continue;
            }
            bool outlet = c == 0 || r == 0 || c == nc - 1 || r == nr - 1;
            for (int k = 0; k < 8 && !outlet; ++k) outlet = isNan(c + kDc[k], r + kDr[k]);
            if (outlet) {
                closed[idx(c, r)] = 1;
                open.push({z.at(c, r), c, r, order++});
            }
        }
    while (!open.empty() || !pit.empty()) {
        Cell cur;
        if (!pit.empty()) {
            cur = pit.front();
            pit.pop();
        } else {
            cur = open.top();
            open.pop();
        }
        for (int k = 0; k < 8; ++k) {
            const int c = cur.c + kDc[k], r = cur.r + kDr[k];
            if (c < 0 || r < 0 || c >= nc || r >= nr || closed[idx(c, r)]) continue;
            closed[idx(c, r)] = 1;
            const double raised = std::nextafter(cur.z, std::numeric_limits<double>::infinity());
            if (z.at(c, r) <= raised) {
                z.at(c, r) = raised;
                pit.push({raised, c, r, order++});
            } else {
                open.push({z.at(c, r), c, r, order++});
            }
        }
    }
    return z;
}

std::vector<Point2> steepestDescentPath(const Raster& filled, const Point2& start) {
    if (!filled.contains(start[0], start[1])) throw std::invalid_argument("the start point lies outside the DEM");
    const int nc = filled.cols(), nr = filled.rows();
    int c = std::min(nc - 1, static_cast<int>((start[0] - filled.originX()) / filled.cellSize()));
    int r = std::min(nr - 1, static_cast<int>((filled.originY() - start[1]) / filled.cellSize()));
    std::vector<Point2> out{{filled.cellCenterX(c), filled.cellCenterY(r)}};
    // Each step strictly descends (fillDepressions), so the walk ends; the bound is a guard.
    for (std::size_t steps = 0; steps < static_cast<std::size_t>(nc) * nr; ++steps) {
        if (c == 0 || r == 0 || c == nc - 1 || r == nr - 1) break;
        const double z0 = filled.at(c, r);
        int best = -1;
        double bestSlope = 0.0;
        for (int k = 0; k < 8; ++k) {
            const double zn = filled.at(c + kDc[k], r + kDr[k]);
            if (std::isnan(zn)) continue;
            const double slope = (z0 - zn) / ((k % 2) ? std::sqrt(2.0) : 1.0);
            if (slope > bestSlope) bestSlope = slope, best = k;
        }
        if (best < 0) break;  // a NaN-bordered outlet
        c += kDc[best];
        r += kDr[best];
        out.push_back({filled.cellCenterX(c), filled.cellCenterY(r)});
    }
    return out;
}

std::vector<Point2> smoothPath(const std::vector<Point2>& points, int halfWindow, double tolerance) {
    const std::size_t n = points.size();
    if (n < 3) return points;
    std::vector<Point2> avg(points);
    for (std::size_t i = 1; i + 1 < n; ++i) {
        // The window shrinks near the ends so that it stays centred on vertex i.
        const std::size_t h = std::min<std::size_t>({static_cast<std::size_t>(halfWindow), i, n - 1 - i});
        Point2 s{0, 0};
        for (std::size_t j = i - h; j <= i + h; ++j) s[0] += points[j][0], s[1] += points[j][1];
        avg[i] = {s[0] / (2 * h + 1), s[1] / (2 * h + 1)};
    }
    std::vector<bool> keep(n, false);
    keep.front() = keep.back() = true;
    simplify(avg, 0, n - 1, tolerance, keep);
    std::vector<Point2> out;
    for (std::size_t i = 0; i < n; ++i)
        if (keep[i]) out.push_back(avg[i]);
    return out;
}

}  // namespace rockslide
