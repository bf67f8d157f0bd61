#pragma once
// Pixel-wise comparison of a simulated impact/deposit area with an observed one, with the
// validation parameters of r.avaflow (Mergili et al. 2017, Geosci. Model Dev. 10, 553-569,
// sect. 2.6 and Table 3; also Formetta et al. 2016 for D2PC):
//   CSI  = TP / (TP + FP + FN)                               critical success index, 1 = perfect
//   HSS  = 2 (TP TN - FP FN) / ((TP+FN)(FN+TN) + (TP+FP)(FP+TN))   Heidke skill score, 1 = perfect
//   rTP  = TP / (TP + FN),  rFP = FP / (FP + TN)
//   D2PC = sqrt((1 - rTP)^2 + rFP^2)                         distance to perfect classification
//                                                            in ROC space, 0 = perfect
//   FoC  = (TP + FP) / (TP + FN)                             factor of conservativeness: simulated
//                                                            over observed area, 1 = neither
//                                                            over- nor under-estimated
//   SPI  = (CSI + (1 - D2PC) + (1 - min(1, |1 - FoC|))) / 3 combined index, 1 = perfect.
// SPI is our reading of r.avaflow's combined score: each of CSI, D2PC and FoC mapped to [0, 1]
// with 1 = perfect and averaged with equal weight (its exact published form could not be
// checked here; the three inputs are always reported beside it).
//
// TN depends on the domain over which the comparison is made (a large empty grid makes TN, and
// with it HSS and rFP, arbitrarily good). Two choices:
//   Grid:              TN = cells of the grid (with valid data) outside both areas;
//   MultipleOfObserved: the domain is k times the observed area (r.avaflow uses k = 5), so
//                       TN = max(0, k (TP + FN) - TP - FP - FN).
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "terrain/Raster.hpp"

namespace rockslide {

struct ConfusionMatrix {
    double tp = 0, fp = 0, fn = 0, tn = 0;  // cell counts (double: TN may be derived)
};

enum class NegativeDomain { Grid, MultipleOfObserved };

struct ValidationScores {
    ConfusionMatrix counts;
    double cellArea = 1;  // m^2
    double csi = 0, hss = 0, d2pc = 0, foc = 0, spi = 0, rTP = 0, rFP = 0;
    nlohmann::json toJson() const;
};

// Scores from a confusion matrix. Undefined ratios (a zero denominator) are NaN.
ValidationScores scoresFromCounts(const ConfusionMatrix& m);

// Confusion matrix of simulated >= simThreshold against observed >= obsThreshold on one grid.
// Cells where either raster is NaN are left out. Rasters must share the grid (throws otherwise).
ConfusionMatrix confusion(const Raster& simulated, double simThreshold, const Raster& observed,
                          double obsThreshold, NegativeDomain domain, double domainMultiple = 5.0);

}  // namespace rockslide
