#include "ensemble/RootFinder.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "pipeline/Errors.hpp"

namespace rockslide {

namespace {
struct Node {
    double x, f;  // f: the value used for the secant (an Illinois-halved end's is halved)
    int end;      // -1: the bracket's a, +1: its b, 0: a point of this round
};
}  // namespace

RootResult batchedRoot(const BatchFunction& f, double a, double b, int batch, double xTol, double fTol,
                       int maxEvaluations) {
    if (batch < 1) throw Error(fmt::format("batchedRoot: the batch must be >= 1 (got {})", batch));
    if (!(maxEvaluations >= 2)) throw Error("batchedRoot: needs at least 2 evaluations for the bracket");
    RootResult r;
    auto eval = [&](const std::vector<double>& xs) {
        const std::vector<double> v = f(xs);
        if (v.size() != xs.size())
            throw Error(fmt::format("batchedRoot: {} values for {} points", v.size(), xs.size()));
        ++r.rounds;
        for (std::size_t i = 0; i < xs.size(); ++i) {
            ++r.evaluations;
            r.history.emplace_back(xs[i], v[i]);
            if (!std::isfinite(v[i])) throw Error(fmt::format("batchedRoot: f({}) is not finite", xs[i]));
        }
        return v;
    };
    const std::vector<double> ends = eval({a, b});
    double fa = ends[0], fb = ends[1];
    r.x = std::abs(fa) <= std::abs(fb) ? a : b;
    r.fx = std::abs(fa) <= std::abs(fb) ? fa : fb;
    if (std::abs(r.fx) <= fTol) {
        r.converged = true;
        return r;
    }
    if ((fa > 0) == (fb > 0))
        throw Error(
            fmt::format("no bracket: f({}) = {} and f({}) = {} have the same sign; widen the "
                        "search interval so the target lies between the two ends",
                        a, fa, b, fb));
    if (a > b) {  // the rounds below keep a < b (the secant point is the same either way)
        std::swap(a, b);
        std::swap(fa, fb);
    }
    int side = 0;  // which end was kept last: -1 = a, +1 = b
    while (r.evaluations < maxEvaluations) {
        if (std::abs(b - a) <= xTol) {
            r.converged = true;
            return r;
        }
        const double c = b - fb * (b - a) / (fb - fa);
        std::vector<double> grid;
        for (int k = 1; k < batch; ++k) {
            const double g = a + k * (b - a) / batch;
            if (std::abs(g - c) > 0.5 * xTol) grid.push_back(g);
        }
        const std::size_t budget = static_cast<std::size_t>(maxEvaluations - r.evaluations);
        if (grid.size() + 1 > budget) {
            // The grid points nearest c, the earlier one on a tie.
            std::stable_sort(grid.begin(), grid.end(),
                             [c](double p, double q) { return std::abs(p - c) < std::abs(q - c); });
            grid.resize(budget - 1);
        }
        std::sort(grid.begin(), grid.end());
        std::vector<double> points = {c};
        points.insert(points.end(), grid.begin(), grid.end());
        const std::vector<double> values = eval(points);

        std::vector<Node> nodes = {{a, fa, -1}, {b, fb, +1}};
        bool done = false;
        for (std::size_t i = 0; i < points.size(); ++i) {
            nodes.push_back({points[i], values[i], 0});
            if (std::abs(values[i]) < std::abs(r.fx)) {
                r.x = points[i];
                r.fx = values[i];
            }
            done = done || std::abs(values[i]) <= fTol;
        }
        if (done) {
            r.converged = true;
            return r;
        }
        // A point equal to an end (the secant step rounds onto it near the root) sorts inside
        // it, so that it replaces that end as in the serial method.
        std::sort(nodes.begin(), nodes.end(),
                  [](const Node& p, const Node& q) { return p.x != q.x ? p.x < q.x : p.end < q.end; });
        std::size_t pick = nodes.size();
        double pickF = 0;
        for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
            if ((nodes[i].f > 0) == (nodes[i + 1].f > 0)) continue;
            const double m = std::min(std::abs(nodes[i].f), std::abs(nodes[i + 1].f));
            if (pick == nodes.size() || m < pickF) {
                pick = i;
                pickF = m;
            }
        }
        // a and b have opposite signs, so some neighbouring pair changes sign.
        const Node lo = nodes[pick], hi = nodes[pick + 1];
        const bool keptA = lo.end == -1, keptB = hi.end == +1;
        a = lo.x;
        fa = lo.f;
        b = hi.x;
        fb = hi.f;
        if (keptA) {
            if (side == -1) fa *= 0.5;
            side = -1;
        } else if (keptB) {
            if (side == +1) fb *= 0.5;
            side = +1;
        } else {
            side = 0;
        }
    }
    r.converged = std::abs(b - a) <= xTol;
    return r;
}

RootResult illinoisRoot(const std::function<double(double)>& f, double a, double b, double xTol,
                        double fTol, int maxEvaluations) {
    const BatchFunction each = [&](const std::vector<double>& xs) {
        std::vector<double> v;
        for (double x : xs) v.push_back(f(x));
        return v;
    };
    return batchedRoot(each, a, b, 1, xTol, fTol, maxEvaluations);
}

}  // namespace rockslide
