#pragma once
// What a running stage sees: its options, the folder it writes to, its inputs' folders, the
// provenance to stamp into every file, progress, the thread count and a persistent scratch folder.
#include <filesystem>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "pipeline/Options.hpp"
#include "pipeline/Progress.hpp"
#include "pipeline/Provenance.hpp"

namespace rockslide {

class StageContext {
public:
    StageContext(const Options& options, std::filesystem::path outputDir,
                 std::map<std::string, std::filesystem::path> inputDirs,
                 std::filesystem::path scratchDir, Provenance provenance, int threads);

    const Options& options() const { return m_options; }
    // Temporary during the run; renamed into place when run() returns.
    const std::filesystem::path& outputDir() const { return m_outputDir; }
    std::filesystem::path output(const std::string& fileName) const { return m_outputDir / fileName; }
    // The finished folder of an upstream stage named in inputs(). Throws if it is not one.
    const std::filesystem::path& inputDir(const std::string& stage) const;
    // Survives a failed or killed run of the same stage key (checkpoints live here); removed
    // once the stage succeeds.
    const std::filesystem::path& scratchDir() const { return m_scratchDir; }
    const Provenance& provenance() const { return m_provenance; }
    Progress& progress() { return m_progress; }
    int threads() const { return m_threads; }
    // Headline numbers for the manifest and the run summary.
    nlohmann::json& summary() { return m_summary; }
    const nlohmann::json& summary() const { return m_summary; }

private:
    const Options& m_options;
    std::filesystem::path m_outputDir;
    std::map<std::string, std::filesystem::path> m_inputDirs;
    std::filesystem::path m_scratchDir;
    Provenance m_provenance;
    Progress m_progress;
    int m_threads;
    nlohmann::json m_summary = nlohmann::json::object();
};

}  // namespace rockslide
