#include "pipeline/StageContext.hpp"

#include "pipeline/Errors.hpp"

namespace rockslide {

StageContext::StageContext(const Options& options, std::filesystem::path outputDir,
                           std::map<std::string, std::filesystem::path> inputDirs,
                           std::filesystem::path scratchDir, Provenance provenance, int threads)
    : m_options(options),
      m_outputDir(std::move(outputDir)),
      m_inputDirs(std::move(inputDirs)),
      m_scratchDir(std::move(scratchDir)),
      m_provenance(std::move(provenance)),
      m_progress(m_provenance.stage),
      m_threads(threads) {}

const std::filesystem::path& StageContext::inputDir(const std::string& stage) const {
    auto it = m_inputDirs.find(stage);
    if (it == m_inputDirs.end())
        throw Error("stage " + m_provenance.stage + " reads '" + stage + "', which is not among its inputs()");
    return it->second;
}

}  // namespace rockslide
