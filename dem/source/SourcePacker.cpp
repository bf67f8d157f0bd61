#include "dem/source/SourcePacker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include <fmt/format.h>

#include "dem/Errors.hpp"

namespace rockslide::dem {

namespace {

constexpr double kPi = std::numbers::pi;

// A uniform cell grid over the particles' bounding box, rebuilt for each sweep (counting sort).
class CellGrid {
public:
    void build(const std::vector<Vec3>& x, double cell) {
        m_cell = cell;
        m_lo = Vec3::Constant(std::numeric_limits<double>::infinity());
        Vec3 hi = -m_lo;
        for (const Vec3& p : x) {
            m_lo = m_lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
        for (int d = 0; d < 3; ++d) m_n[d] = std::max(1, static_cast<int>((hi[d] - m_lo[d]) / cell) + 1);
        const std::size_t cells = static_cast<std::size_t>(m_n[0]) * m_n[1] * m_n[2];
        m_start.assign(cells + 1, 0);
        m_of.resize(x.size());
        for (std::size_t i = 0; i < x.size(); ++i) {
            m_of[i] = cellIndex(x[i]);
            ++m_start[m_of[i] + 1];
        }
        for (std::size_t c = 0; c < cells; ++c) m_start[c + 1] += m_start[c];
        m_items.resize(x.size());
        std::vector<std::int64_t> fill(m_start.begin(), m_start.end() - 1);
        for (std::size_t i = 0; i < x.size(); ++i) m_items[fill[m_of[i]]++] = static_cast<std::int32_t>(i);
    }
    template <typename F>
    void forNeighbours(const Vec3& p, F&& f) const {
        int c[3];
        for (int d = 0; d < 3; ++d) c[d] = std::clamp(static_cast<int>((p[d] - m_lo[d]) / m_cell), 0, m_n[d] - 1);
        for (int i = std::max(0, c[0] - 1); i <= std::min(m_n[0] - 1, c[0] + 1); ++i)
            for (int j = std::max(0, c[1] - 1); j <= std::min(m_n[1] - 1, c[1] + 1); ++j)
                for (int k = std::max(0, c[2] - 1); k <= std::min(m_n[2] - 1, c[2] + 1); ++k) {
                    const std::size_t cell = (static_cast<std::size_t>(k) * m_n[1] + j) * m_n[0] + i;
                    for (std::int64_t e = m_start[cell]; e < m_start[cell + 1]; ++e) f(m_items[e]);
                }
    }

private:
    std::size_t cellIndex(const Vec3& p) const {
        int c[3];
        for (int d = 0; d < 3; ++d) c[d] = std::clamp(static_cast<int>((p[d] - m_lo[d]) / m_cell), 0, m_n[d] - 1);
        return (static_cast<std::size_t>(c[2]) * m_n[1] + c[1]) * m_n[0] + c[0];
    }
    double m_cell = 1.0;
    Vec3 m_lo;
    int m_n[3] = {1, 1, 1};
    std::vector<std::int64_t> m_start;
    std::vector<std::size_t> m_of;
    std::vector<std::int32_t> m_items;
};

// Verlet neighbour lists (pairs closer than r_i + r_j + skin), rebuilt only when particles have
// moved or grown by more than the skin allows, so a sweep visits ~12 candidates, not ~80.
class NeighbourList {
public:
    void ensure(const std::vector<Vec3>& x, const std::vector<double>& r, double rMax, CellGrid& cells,
                int threads) {
        if (valid(x, r)) return;
        m_skin = 0.3 * rMax;
        cells.build(x, 2.0 * rMax + m_skin);
        const std::int64_t n = static_cast<std::int64_t>(x.size());
        std::vector<std::vector<std::int32_t>> lists(n);
#pragma omp parallel for schedule(static) num_threads(threads)
        for (std::int64_t i = 0; i < n; ++i) {
            cells.forNeighbours(x[i], [&](std::int32_t j) {
                if (j != i && (x[i] - x[j]).norm() < r[i] + r[j] + m_skin) lists[i].push_back(j);
            });
            std::sort(lists[i].begin(), lists[i].end());
        }
        m_start.assign(n + 1, 0);
        for (std::int64_t i = 0; i < n; ++i) m_start[i + 1] = m_start[i] + static_cast<std::int64_t>(lists[i].size());
        m_items.resize(m_start[n]);
        for (std::int64_t i = 0; i < n; ++i) std::copy(lists[i].begin(), lists[i].end(), m_items.begin() + m_start[i]);
        m_x = x;
        m_r = r;
    }
    template <typename F>
    void forNeighbours(std::int64_t i, F&& f) const {
        for (std::int64_t e = m_start[i]; e < m_start[i + 1]; ++e) f(m_items[e]);
    }

private:
    bool valid(const std::vector<Vec3>& x, const std::vector<double>& r) const {
        if (m_x.size() != x.size()) return false;
        double moved = 0.0, grown = 0.0;
        for (std::size_t i = 0; i < x.size(); ++i) {
            moved = std::max(moved, (x[i] - m_x[i]).norm());
            grown = std::max(grown, r[i] - m_r[i]);
        }
        return 2.0 * (moved + grown) < m_skin;
    }
    double m_skin = 0.0;
    std::vector<Vec3> m_x;
    std::vector<double> m_r;
    std::vector<std::int64_t> m_start;
    std::vector<std::int32_t> m_items;
};

// Signed clearance of a sphere from the slip surface and from the top surface, along the
// slip-surface normal (vertical distance times n_z): negative means penetration.
struct Clearance {
    double bottom, top;
    Vec3 normal;
};

Clearance clearance(const SourceGrid& g, const Vec3& x, double r) {
    const Vec3 n = g.bottomNormal(x.x(), x.y());
    return {(x.z() - g.bottomAt(x.x(), x.y())) * n.z() - r, (g.topAt(x.x(), x.y()) - x.z()) * n.z() - r, n};
}

struct Residual {
    double worst = 0.0;  // largest overlap / radius
    double mean = 0.0;   // mean over particles of their largest overlap / radius
};

// One Jacobi relaxation sweep; returns the overlaps before the move.
Residual relax(const SourceGrid& g, std::vector<Vec3>& x, const std::vector<double>& r, double rMax,
             std::vector<Vec3>& move, CellGrid& cells, NeighbourList& list, int threads) {
    list.ensure(x, r, rMax, cells, threads);
    const std::int64_t n = static_cast<std::int64_t>(x.size());
    double worst = 0.0, total = 0.0;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(max : worst) reduction(+ : total)
    for (std::int64_t i = 0; i < n; ++i) {
        Vec3 d = Vec3::Zero();
        double mine = 0.0;
        list.forNeighbours(i, [&](std::int32_t j) {
            const Vec3 dx = x[i] - x[j];
            const double dist = dx.norm();
            const double overlap = r[i] + r[j] - dist;
            if (overlap <= 0.0) return;
            mine = std::max(mine, overlap / std::min(r[i], r[j]));
            const Vec3 dir = dist > 1e-12 ? Vec3(dx / dist) : Vec3(Vec3::UnitX() * (j < i ? 1.0 : -1.0));
            d += dir * (0.5 * overlap);
        });
        const Clearance c = clearance(g, x[i], r[i]);
        if (c.bottom < 0) {
            d -= c.normal * c.bottom;
            mine = std::max(mine, -c.bottom / r[i]);
        }
        // Where the mass is thinner than the sphere (tapering edges) the slip surface wins and
        // the sphere sticks out of the top.
        const double room = c.bottom + c.top + 2 * r[i];
        if (c.top < 0 && room >= 2 * r[i]) {
            d += c.normal * c.top;
            mine = std::max(mine, -c.top / r[i]);
        }
        move[i] = d;
        worst = std::max(worst, mine);
        total += mine;
    }
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t i = 0; i < n; ++i) {
        const Vec3 next = x[i] + move[i];
        // The part outlines (cell edges, axis-aligned) bound the pack laterally by centres: a
        // move that would leave them keeps the components that stay inside.
        if (g.partAt(next.x(), next.y()) > 0) {
            x[i] = next;
        } else {
            if (g.partAt(next.x(), x[i].y()) > 0)
                x[i].x() = next.x();
            else if (g.partAt(x[i].x(), next.y()) > 0)
                x[i].y() = next.y();
            x[i].z() = next.z();
        }
    }
    return {worst, total / static_cast<double>(n)};
}

// The radii before packing: uniform in [1, ratio], scaled to the initial solid fraction of the
// source's bulk volume. Draws `count` values from `rng`.
std::vector<double> initialRadii(const PackingOptions& o, double bulkVolume, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<double> r(static_cast<std::size_t>(o.count));
    double vol = 0.0;
    for (double& ri : r) {
        ri = 1.0 + (o.radiusRatio - 1.0) * unit(rng);
        vol += 4.0 / 3.0 * kPi * ri * ri * ri;
    }
    const double scale = std::cbrt(o.initialSolidFraction * bulkVolume / vol);
    for (double& ri : r) ri *= scale;
    return r;
}

// The thickness below which half the source volume lies (cells weighted by their volume).
double medianThickness(const SourceGrid& g) {
    std::vector<double> t;
    double total = 0.0;
    for (std::size_t c = 0; c < g.thickness.size(); ++c)
        if (g.part[c] > 0 && g.thickness[c] > 0) {
            t.push_back(g.thickness[c]);
            total += g.thickness[c];
        }
    std::sort(t.begin(), t.end());
    double acc = 0.0;
    for (double ti : t)
        if ((acc += ti) >= 0.5 * total) return ti;
    return t.empty() ? 0.0 : t.back();
}

// Rounds up to two significant digits (1359 -> 1400).
long roundUpTwoDigits(double n) {
    double unitStep = 1.0;
    while (n / unitStep >= 100.0) unitStep *= 10.0;
    return static_cast<long>(std::ceil(n / unitStep) * unitStep);
}

}  // namespace

FillCheck SourcePacker::fillCheck(const SourceGrid& g) const {
    g.check();
    std::mt19937_64 rng(m_options.seed);
    const std::vector<double> r = initialRadii(m_options, g.bulkVolume(), rng);
    FillCheck f;
    f.largestDiameter = 2.0 * *std::max_element(r.begin(), r.end());
    f.medianThickness = medianThickness(g);
    f.fits = f.largestDiameter <= kMaxDiameterToThickness * f.medianThickness;
    // Sphere diameters scale as count^(-1/3).
    const double ratio = f.largestDiameter / (kSuggestedDiameterToThickness * f.medianThickness);
    f.suggestedCount = std::max<long>(m_options.count, roundUpTwoDigits(m_options.count * ratio * ratio * ratio));
    return f;
}

SourcePacker::SourcePacker(PackingOptions options) : m_options(options) {
    if (options.count < 2 || !(options.radiusRatio >= 1.0) || !(options.bondGapRatio >= 0.0) ||
        !(options.initialSolidFraction > 0.0 && options.initialSolidFraction < 0.5))
        throw ParameterError("source_packing",
                             "need count >= 2, radius ratio >= 1, bond gap ratio >= 0 "
                              "and an initial solid fraction in (0, 0.5)");
}

SourcePacking SourcePacker::pack(const SourceGrid& g) const {
    g.check();
    const PackingOptions& o = m_options;
    const int threads = std::max(1, o.threads);
    SourcePacking out;
    out.bulkVolume = g.bulkVolume();
    const std::size_t n = static_cast<std::size_t>(o.count);

    const int parts = g.partCount();
    if (!o.monitors.empty() && static_cast<int>(o.monitors.size()) != parts)
        throw ParameterError("monitors",
                             fmt::format("{} monitor counts for a source of {} part(s)", o.monitors.size(), parts),
                             fmt::format("give one count per part ({})", parts));
    const FillCheck fill = fillCheck(g);
    if (!fill.fits)
        throw ParameterError(
            "particle_count",
            fmt::format("{} particles cannot fill the source: at the initial solid fraction {:g} the largest sphere is "
                        "already {:.3g} m across, more than {:g} of the source's median thickness ({:.3g} m), so the "
                        "grown pack would not fit between the slip surface and the top (its porosity would come out "
                        "far below {:g})",
                        o.count, o.initialSolidFraction, fill.largestDiameter, kMaxDiameterToThickness,
                        fill.medianThickness, o.minPorosity),
            fmt::format("use at least {} particles", fill.suggestedCount));

    std::mt19937_64 rng(o.seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    // Radii uniform in [Rmin, ratio Rmin], scaled to the initial solid fraction.
    std::vector<double> r = initialRadii(o, out.bulkVolume, rng);

    // Seed centres: a cell with probability proportional to its thickness, uniform inside it.
    std::vector<double> cdf;
    std::vector<std::size_t> cellIds;
    double acc = 0.0;
    for (std::size_t c = 0; c < g.thickness.size(); ++c) {
        if (g.part[c] > 0 && g.thickness[c] > 0) {
            acc += g.thickness[c];
            cdf.push_back(acc);
            cellIds.push_back(c);
        }
    }
    std::vector<Vec3> x(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double u = unit(rng) * acc;
        const std::size_t k = std::min<std::size_t>(std::lower_bound(cdf.begin(), cdf.end(), u) - cdf.begin(), cdf.size() - 1);
        const int col = static_cast<int>(cellIds[k] % g.cols), row = static_cast<int>(cellIds[k] / g.cols);
        const double px = g.originX + (col + unit(rng)) * g.cellSize;
        const double py = g.originY - (row + unit(rng)) * g.cellSize;
        const double zb = g.bottomAt(px, py), zt = g.topAt(px, py);
        x[i] = Vec3(px, py, zb + (zt - zb) * (0.1 + 0.8 * unit(rng)));
    }

    // Radius expansion.
    CellGrid cells;
    NeighbourList list;
    std::vector<Vec3> move(n);
    double rMax = *std::max_element(r.begin(), r.end());
    // A growth step is accepted when the mean overlap is below the tolerance and the largest
    // below ten times it (a few jammed pairs must not stop the growth; the final per-particle
    // shrink removes them).
    auto relaxAll = [&]() {
        Residual res;
        for (int s = 0; s < o.sweepsPerGrowth; ++s) {
            res = relax(g, x, r, rMax, move, cells, list, threads);
            ++out.sweeps;
            if (res.mean < o.overlapTolerance && res.worst < 10 * o.overlapTolerance) return true;
        }
        return false;
    };
    // The seeded cloud first: relax it, shrinking it until it relaxes (it may be crowded).
    for (int s = 0; s < 40 && !relaxAll(); ++s) {
        for (double& ri : r) ri *= 0.97;
        rMax *= 0.97;
    }
    // Adaptive growth: a relaxed step lets the next one grow a little faster, a failed one is
    // undone and halves the growth; the pack is jammed when the growth becomes negligible.
    double growth = 1.02;
    std::vector<Vec3> savedX = x;
    std::vector<double> savedR = r;
    for (int step = 0; step < o.maxGrowthSteps && growth - 1.0 > 1e-4 && out.sweeps < o.maxSweeps; ++step) {
        for (double& ri : r) ri *= growth;
        rMax *= growth;
        ++out.growthSteps;
        if (relaxAll()) {
            savedX = x;
            savedR = r;
            growth = 1.0 + std::min(0.02, 1.25 * (growth - 1.0));
        } else {
            x = savedX;
            r = savedR;
            rMax /= growth;
            growth = 1.0 + 0.5 * (growth - 1.0);
        }
    }
    x = savedX;
    r = savedR;
    // Settle the accepted pack further before removing the residual overlaps.
    for (int s = 0; s < o.finalSweeps; ++s) {
        ++out.sweeps;
        if (relax(g, x, r, rMax, move, cells, list, threads).worst < 0.1 * o.overlapTolerance) break;
    }

    // Shrink each radius by half its largest pair overlap (all of a surface penetration), so
    // no pair or surface is pressed at the start: r_i + r_j - d <= ov_ij - ov_ij/2 - ov_ij/2.
    cells.build(x, 2.0 * rMax);
    std::vector<double> cut(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        cells.forNeighbours(x[i], [&](std::int32_t j) {
            if (static_cast<std::size_t>(j) == i) return;
            const double overlap = r[i] + r[j] - (x[i] - x[j]).norm();
            if (overlap > 0) cut[i] = std::max(cut[i], 0.5 * overlap * (1 + 1e-9));
        });
        const Clearance c = clearance(g, x[i], r[i]);
        cut[i] = std::max(cut[i], -c.bottom * (1 + 1e-9));
        if (c.bottom + c.top >= 0) cut[i] = std::max(cut[i], -c.top * (1 + 1e-9));
    }
    for (std::size_t i = 0; i < n; ++i) r[i] -= cut[i];

    out.position = x;
    out.radius = r;
    out.part.resize(n);
    out.partCount.assign(static_cast<std::size_t>(parts), 0);
    for (std::size_t i = 0; i < n; ++i) {
        out.part[i] = g.partAt(x[i].x(), x[i].y());
        if (out.part[i] < 1 || out.part[i] > parts)
            throw SimulationError(0, 0.0, static_cast<std::int64_t>(i),
                                  "source packing: particle centre left the source parts");
        ++out.partCount[out.part[i] - 1];
        out.solidVolume += 4.0 / 3.0 * kPi * r[i] * r[i] * r[i];
    }
    out.porosity = 1.0 - out.solidVolume / out.bulkVolume;
    for (int p = 1; p <= parts; ++p)
        if (out.partCount[static_cast<std::size_t>(p) - 1] == 0)
            throw ParameterError("particle_count",
                                 fmt::format("part {} of {} received no particle ({} in all): the parts must all hold "
                                             "particles",
                                             p, parts, o.count),
                                 "use more particles");
    if (out.porosity < o.minPorosity)
        throw ParameterError(
            "particle_count",
            fmt::format("{} particles cannot fill the source: the pack's porosity is {:.3g}, below {:g} (the spheres "
                        "grew wider than the source is thick and cross its top and bottom; largest {:.3g} m across "
                        "against a median thickness of {:.3g} m)",
                        o.count, out.porosity, o.minPorosity, 2.0 * *std::max_element(r.begin(), r.end()),
                        fill.medianThickness),
            fmt::format("use at least {} particles",
                        std::max(fill.suggestedCount, roundUpTwoDigits(1.5 * static_cast<double>(o.count)))));
    if (out.porosity > o.maxPorosity)
        throw ParameterError(
            "particle_count",
            fmt::format("{} particles packed loose: porosity {:.3g}, above {:g} (the relaxation ran out of sweeps "
                        "before the spheres jammed)",
                        o.count, out.porosity, o.maxPorosity),
            "raise the overlap tolerance, or change the particle count");

    // Neighbours within the gap; bonds only inside a part (the scarps stay open).
    std::size_t neighbours = 0;
    for (std::size_t i = 0; i < n; ++i) {
        std::vector<std::int32_t> js;
        cells.forNeighbours(x[i], [&](std::int32_t j) {
            if (static_cast<std::size_t>(j) > i) js.push_back(j);
        });
        std::sort(js.begin(), js.end());
        for (std::int32_t j : js) {
            const double gap = (x[i] - x[j]).norm() - r[i] - r[j];
            if (gap > o.bondGapRatio * std::min(r[i], r[j])) continue;
            ++neighbours;
            if (out.part[i] == out.part[j])
                out.bonds.emplace_back(static_cast<std::int32_t>(i), j);
            else
                ++out.crossPartNeighbours;
        }
    }
    out.coordinationNumber = 2.0 * neighbours / n;
    out.bondCoordination = 2.0 * out.bonds.size() / n;

    // Monitoring particles: in each part, among the top layer (the sphere's top within one
    // radius of the surface), spread by farthest-point sampling in plan from the particle
    // nearest the part's centroid.
    out.monitor.assign(n, 0);
    int next = 1;
    for (int p = 1; p <= parts && !o.monitors.empty(); ++p) {
        const int want = o.monitors[static_cast<std::size_t>(p) - 1];
        if (want <= 0) continue;
        std::vector<std::int32_t> members;
        for (std::size_t i = 0; i < n; ++i)
            if (out.part[i] == p) members.push_back(static_cast<std::int32_t>(i));
        if (static_cast<int>(members.size()) < want)
            throw ParameterError("source_packing",
                                 "part " + std::to_string(p) + " has " +
                                      std::to_string(members.size()) + " particles, fewer than its " +
                                      std::to_string(want) + " monitors (use more particles)");
        auto depth = [&](std::int32_t i) { return g.topAt(x[i].x(), x[i].y()) - x[i].z() - r[i]; };
        std::vector<std::int32_t> cand;
        for (std::int32_t i : members)
            if (depth(i) <= r[i]) cand.push_back(i);
        if (static_cast<int>(cand.size()) < want) {
            cand = members;
            std::stable_sort(cand.begin(), cand.end(), [&](auto a, auto b) { return depth(a) < depth(b); });
            cand.resize(std::min<std::size_t>(cand.size(), std::max<std::size_t>(3 * want, want)));
        }
        Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
        for (std::int32_t i : cand) centroid += x[i].head<2>();
        centroid /= static_cast<double>(cand.size());
        std::vector<double> minDist(cand.size(), std::numeric_limits<double>::infinity());
        std::size_t pick = 0;
        for (std::size_t k = 1; k < cand.size(); ++k)
            if ((x[cand[k]].head<2>() - centroid).norm() < (x[cand[pick]].head<2>() - centroid).norm()) pick = k;
        for (int m = 0; m < want; ++m) {
            out.monitor[cand[pick]] = next++;
            for (std::size_t k = 0; k < cand.size(); ++k)
                minDist[k] = std::min(minDist[k], (x[cand[k]].head<2>() - x[cand[pick]].head<2>()).norm());
            pick = static_cast<std::size_t>(std::max_element(minDist.begin(), minDist.end()) - minDist.begin());
        }
    }
    return out;
}

}  // namespace rockslide::dem
