#pragma once
// Fills a source volume (between the slip surface and the pre-event surface, over the cells of
// its parts 1..P, any P >= 1) with N spheres in a dense random packing, then installs parallel-bond pairs and
// picks monitoring particles.
//
// Method: radius expansion with geometric overlap relaxation (in the spirit of PFC's radius
// expansion and of Jodrey & Tory 1985): particles are seeded at random at a low solid fraction,
// then their radii grow by a common factor; after each growth, Jacobi sweeps move every
// particle by half of each overlap with its neighbours and out of the slip and top surfaces,
// until the largest overlap is below a tolerance. A growth step that cannot be relaxed is
// undone and retried with half the growth, until the growth is negligible: the pack is then
// jammed. Finally all radii shrink by the residual overlap so the pack starts force-free.
// Deterministic for a seed and any thread count (Jacobi sweeps, fixed neighbour order).
//
// Too few particles cannot fill a source: spheres grown to fill the volume become thicker than
// the mass, cross its top and bottom surfaces, and the packing porosity comes out negative
// (200 particles on the Wenjiagou source: -6.4). The packer refuses such a count before it
// packs when the largest sphere at the initial solid fraction is already wider than
// kMaxDiameterToThickness of the source's median thickness (fillCheck), and after packing when
// the porosity is outside [minPorosity, maxPorosity]; both name "particle_count" and a count
// that fills the source.
#include <cstdint>
#include <utility>
#include <vector>

#include "dem/Types.hpp"
#include "dem/source/SourceGrid.hpp"

namespace rockslide::dem {

struct PackingOptions {
    int count = 12500;            // particles
    double radiusRatio = 1.66;    // Rmax / Rmin, radii uniform in [Rmin, Rmax]
    std::uint64_t seed = 20080512;
    // Pairs whose surface gap is at most bondGapRatio * min(Ri, Rj) are neighbours: they count
    // towards the coordination number and, within one part, receive a bond.
    double bondGapRatio = 0.05;
    // Monitoring particles per part (index part - 1): as many entries as the source has parts
    // (Wenjiagou: 15, 16, 25), or empty for none.
    std::vector<int> monitors;
    // Mean overlap / radius accepted after a growth step (the largest may be ten times it);
    // the final sweeps and a per-particle shrink remove what is left. Loose on purpose: the
    // relaxation is diffusive, so a strict tolerance spends the sweep budget on tiny growths
    // (measured on a 12,500-sphere, 35 m slab: 2e-3 -> porosity 0.64, 5e-2 -> 0.46).
    double overlapTolerance = 5e-2;
    int sweepsPerGrowth = 30;
    int finalSweeps = 300;
    int maxGrowthSteps = 2000;
    int maxSweeps = 600;  // bounds the run time (about 1 ms per 1000 particles per sweep)
    double initialSolidFraction = 0.25;
    // A packing porosity outside this range is an error (a pack of spheres with a ratio of
    // radii below 2 jams between about 0.36 and 0.55 here; far outside, the spheres do not fit
    // the source or did not grow).
    double minPorosity = 0.25, maxPorosity = 0.65;
    int threads = 1;
};

// The check made before packing (SourcePacker::fillCheck).
struct FillCheck {
    double largestDiameter = 0.0;    // m, of the largest sphere at the initial solid fraction
    double medianThickness = 0.0;    // m, half the source volume is thinner than this
    bool fits = true;                // largestDiameter <= kMaxDiameterToThickness x median
    long suggestedCount = 0;         // a count whose largest sphere is kSuggestedDiameterToThickness
                                     // x the median (>= the count; rounded up to two digits)
};

struct SourcePacking {
    std::vector<Vec3> position;                              // m, local frame
    std::vector<double> radius;                              // m
    std::vector<std::int32_t> part;                          // 1..P
    std::vector<std::int32_t> monitor;                       // 0, or monitor index + 1
    std::vector<std::pair<std::int32_t, std::int32_t>> bonds;  // i < j, same part
    double bulkVolume = 0.0;          // m^3, of the source volume
    double solidVolume = 0.0;         // m^3, sum of sphere volumes
    double porosity = 0.0;            // 1 - solid / bulk
    double coordinationNumber = 0.0;  // mean neighbours per particle (all pairs within the gap)
    double bondCoordination = 0.0;    // 2 bonds / N
    std::size_t crossPartNeighbours = 0;  // neighbour pairs left unbonded across the scarps
    int growthSteps = 0, sweeps = 0;
    std::vector<int> partCount;  // particles per part (index part - 1), P entries, each >= 1
};

class SourcePacker {
public:
    // Measured on the Wenjiagou source (2,000-cell median thickness 41.3 m) and the tiny chute
    // (14.3 m): packs fail (negative porosity) from a ratio of 0.70 and 0.67, and fill from
    // 0.69 and 0.65 down. Refusing above 0.72 before packing never refuses a count that
    // packs; the band between is caught by the porosity check after packing.
    static constexpr double kMaxDiameterToThickness = 0.72;
    static constexpr double kSuggestedDiameterToThickness = 0.6;

    explicit SourcePacker(PackingOptions options);
    // The largest sphere against the source's thickness, before packing (cheap: draws radii).
    FillCheck fillCheck(const SourceGrid& grid) const;
    // Throws ParameterError on an empty source or impossible options.
    SourcePacking pack(const SourceGrid& grid) const;

private:
    PackingOptions m_options;
};

}  // namespace rockslide::dem
