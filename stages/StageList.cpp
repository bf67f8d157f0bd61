#include "stages/StageList.hpp"

#include <memory>

#include "stages/AnalyseStage.hpp"
#include "stages/CalibrateUcsStage.hpp"
#include "stages/RenderStage.hpp"
#include "stages/SimulateStage.hpp"
#include "stages/SourceStage.hpp"
#include "stages/TerrainIngestStage.hpp"
#include "stages/TerrainMeshStage.hpp"
#include "stages/TerrainProductsStage.hpp"
#include "stages/TerrainSiteStage.hpp"

namespace rockslide {

void registerStages(Registry& registry) {
    registry.add(std::make_unique<TerrainSiteStage>());
    registry.add(std::make_unique<TerrainIngestStage>());
    registry.add(std::make_unique<TerrainMeshStage>());
    registry.add(std::make_unique<TerrainProductsStage>());
    registry.add(std::make_unique<SourceStage>());
    registry.add(std::make_unique<SimulateStage>());
    registry.add(std::make_unique<AnalyseStage>());
    registry.add(std::make_unique<RenderStage>());
    registry.add(std::make_unique<CalibrateUcsStage>());
}

}  // namespace rockslide
