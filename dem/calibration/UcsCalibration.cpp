#include "dem/calibration/UcsCalibration.hpp"

#include <algorithm>
#include <cmath>

namespace rockslide::dem {

UcsCalibration::UcsCalibration(UcsSetup start, UcsTargets targets) : m_start(start), m_targets(targets) {}

double UcsCalibration::worstError(const UcsResult& r, const UcsTargets& t) {
    return std::max({std::abs(r.youngsModulus / t.youngsModulus - 1.0), std::abs(r.poissonRatio / t.poissonRatio - 1.0),
                     std::abs(r.ucs / t.ucs - 1.0)});
}

std::vector<UcsIteration> UcsCalibration::run(const std::function<void(const UcsIteration&)>& onIteration) const {
    std::vector<UcsIteration> out;
    UcsSetup s = m_start;
    for (int it = 0; it < m_targets.maxIterations; ++it) {
        UcsIteration step;
        step.setup = s;
        step.result = UcsTest(s).run();
        step.withinTolerance = worstError(step.result, m_targets) <= m_targets.tolerance;
        out.push_back(step);
        if (onIteration) onIteration(step);
        if (step.withinTolerance) break;
        const UcsResult& r = step.result;
        // E ~ stiffness: scale all four stiffnesses.
        const double kScale = std::clamp(m_targets.youngsModulus / r.youngsModulus, 1e-3, 1e3);
        // nu rises with kn/ks: move the ratio multiplicatively (ks down to raise nu); a
        // negative or tiny measured nu is treated as 0.02 so the step stays finite.
        const double nu = std::max(r.poissonRatio, 0.02);
        const double ratioStep = std::clamp(std::pow(m_targets.poissonRatio / nu, 1.5), 0.5, 2.0);
        const double ratio = std::clamp(s.contactNormalStiffness / s.contactShearStiffness * ratioStep, 1.0, 10.0);
        s.contactNormalStiffness *= kScale;
        s.contactShearStiffness = s.contactNormalStiffness / ratio;
        s.bond.normalStiffness *= kScale;
        s.bond.shearStiffness = s.bond.normalStiffness / ratio;
        // UCS ~ bond strength.
        const double sScale = std::clamp(m_targets.ucs / r.ucs, 1e-3, 1e3);
        s.bond.tensileStrength *= sScale;
        s.bond.shearStrength *= sScale;
    }
    // The best iteration last.
    auto best = std::min_element(out.begin(), out.end(), [&](const UcsIteration& a, const UcsIteration& b) {
        return worstError(a.result, m_targets) < worstError(b.result, m_targets);
    });
    if (best != out.end() - 1) out.push_back(*best);
    return out;
}

}  // namespace rockslide::dem
