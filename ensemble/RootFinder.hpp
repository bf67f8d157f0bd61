#pragma once
// Bracketed root finding for expensive, slightly noisy functions (one evaluation = one full
// pipeline run): the Illinois variant of regula falsi (Dowell & Jarratt 1971, BIT 11, 168-174).
// Regula falsi keeps a sign-changing bracket [a, b] and tries the secant point
//   c = b - f(b) (b - a) / (f(b) - f(a));
// when the same end is kept twice in a row its function value is halved, which restores
// superlinear convergence (order ~1.44) where plain regula falsi stalls on one side.
//
// The batched form evaluates `batch` points per round, so that a round's pipeline runs can go
// side by side (`rockslide backanalyse --jobs N`): the Illinois point c and the batch - 1
// points a + k (b - a) / batch (k = 1 .. batch - 1) that cut the bracket into equal parts
// (a grid point within xTolerance / 2 of c is dropped: it tells nothing c does not). The new
// bracket is the sign-changing interval between neighbouring points that holds the point of
// smallest |f| (the leftmost such interval on a tie), so it shrinks at least `batch`-fold per
// round on top of the secant step. The points of a round depend only on the bracket and on
// earlier values, never on how many of them run at once: the answer is the same whatever the
// number of parallel jobs. With batch = 1 it is exactly the serial Illinois method above.
#include <functional>
#include <utility>
#include <vector>

namespace rockslide {

struct RootResult {
    double x = 0, fx = 0;
    int evaluations = 0;
    int rounds = 0;  // batches evaluated, the bracket's ends included
    bool converged = false;
    std::vector<std::pair<double, double>> history;  // (x, f(x)) in evaluation order
};

// Values of f at the given points, in their order (evaluated in parallel or not).
using BatchFunction = std::function<std::vector<double>(const std::vector<double>& xs)>;

// Stops when |f(c)| <= fTolerance or the bracket is narrower than xTolerance (returning the
// point with the smallest |f|), or when the next round would exceed maxEvaluations (the last
// round is cut to the budget: c first, then the grid points nearest it; converged = false,
// best point returned). Throws rockslide::Error when f(a) and f(b) have the same sign (no
// bracket), naming both values.
RootResult batchedRoot(const BatchFunction& f, double a, double b, int batch, double xTolerance,
                       double fTolerance, int maxEvaluations);

// batchedRoot with batch = 1, one point at a time.
RootResult illinoisRoot(const std::function<double(double)>& f, double a, double b,
                        double xTolerance, double fTolerance, int maxEvaluations);

}  // namespace rockslide
