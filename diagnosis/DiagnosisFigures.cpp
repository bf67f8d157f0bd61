#include "diagnosis/DiagnosisFigures.hpp"

#include "render/Figures.hpp"
#include "render/PngFile.hpp"

namespace rockslide {

std::vector<std::filesystem::path> writeDiagnosisFigures(const DiagnosisResult& r, const Raster& dem,
                                                         const std::filesystem::path& dir,
                                                         const std::map<std::string, std::string>& provenance) {
    std::filesystem::create_directories(dir);
    std::vector<std::filesystem::path> files;
    const CandidateResult* named = r.candidates.empty() ? nullptr : &r.candidates.front();
    const std::string afterLabel = named && named->effect != "none" ? "After: " + named->effect : "";
    if (r.residualBefore.cols() > 0) {
        const bool hasAfter = !afterLabel.empty() && r.residualAfter.cols() > 0;
        const auto img = renderResidualMaps(dem, r.residualBefore, hasAfter ? r.residualAfter : Raster(),
                                            "Before: seed ensemble mean", afterLabel,
                                            {1600, 1200, "Deposit thickness residual (diagnosis: " + r.effect + ")", {}});
        files.push_back(dir / "residual_maps.png");
        writePng(files.back(), img, provenance);
    }
    AlongPathSeries s;
    for (std::size_t b = 0; b < r.baseAlongPath.size(); ++b) s.chainage.push_back(r.binStart + (b + 0.5) * r.binWidth);
    s.observed = r.observedAlongPath;
    s.baseMean = r.baseAlongPath;
    s.baseSigma = r.baseAlongPathSigma;
    if (!afterLabel.empty()) {
        s.after = named->massAlongPath;
        s.afterLabel = afterLabel;
    }
    if (s.chainage.size() >= 2) {
        files.push_back(dir / "mass_along_path.png");
        writePng(files.back(), renderMassAlongPath(s, {1600, 1200, "Deposit volume along the path", {}}), provenance);
    }
    std::vector<CandidateBar> bars;
    for (const auto& c : r.candidates) bars.push_back({c.effect, c.weight, c.effect == "none" ? 0.0 : c.closedFraction});
    files.push_back(dir / "candidates.png");
    writePng(files.back(), renderCandidateRanking(bars, {1600, 1200, "Candidates: weight and gap closed", {}}), provenance);
    return files;
}

}  // namespace rockslide
