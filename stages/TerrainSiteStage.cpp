#include "stages/TerrainSiteStage.hpp"

#include <chrono>

#include "pipeline/StageContext.hpp"
#include "terrain/ChuteSite.hpp"
#include "terrain/WenjiagouSite.hpp"

namespace rockslide {

std::string TerrainSiteStage::name() const { return "terrain.site"; }
std::string TerrainSiteStage::summary() const {
    return "synthetic site: the Wenjiagou reconstruction (30 m, EPSG:32648) or a tiny test chute";
}

void TerrainSiteStage::declareOptions(OptionSet& o) const {
    o.add("kind", OptionType::String, "which site: the Wenjiagou reconstruction or the tiny test chute")
        .choices({"wenjiagou", "chute"})
        .defaultValue("wenjiagou");
    o.add("resolution_m", OptionType::Number, "cell size; null = the kind's own (30 m Wenjiagou, 10 m chute)")
        .unit("m")
        .min(1.0)
        .max(200.0)
        .nullable()
        .defaultValue(nullptr);
    o.add("seed", OptionType::Integer, "seed of the background relief (away from the path and source)")
        .min(0)
        .max(4294967295.0)
        .defaultValue(1);
    o.add("relief_amplitude_m", OptionType::Number, "amplitude of the seeded background relief (wenjiagou)")
        .unit("m")
        .min(0.0)
        .max(200.0)
        .defaultValue(50.0);
}

std::vector<std::string> TerrainSiteStage::inputs(const Options&) const { return {}; }
void TerrainSiteStage::validate(const Options&, Validator&) const {}
std::vector<std::filesystem::path> TerrainSiteStage::externalFiles(const Options&) const { return {}; }

void TerrainSiteStage::run(StageContext& ctx) const {
    const Options& o = ctx.options();
    SiteData site;
    if (o.string("kind") == "chute") {
        ChuteParams p;
        if (!o.isNull("resolution_m")) p.resolutionM = o.number("resolution_m");
        site = ChuteSite(p).generate();
    } else {
        WenjiagouParams p;
        if (!o.isNull("resolution_m")) p.resolutionM = o.number("resolution_m");
        p.seed = static_cast<unsigned>(o.integer("seed"));
        p.reliefAmplitudeM = o.number("relief_amplitude_m");
        site = WenjiagouSite(p).generate();
    }
    writeSite(site, ctx.outputDir(), ctx.provenance().attributes(), ctx.provenance().toJson());
    auto& s = ctx.summary();
    s["kind"] = site.kind;
    s["cells"] = {site.dem.cols(), site.dem.rows()};
    for (const char* k : {"min_elevation_m", "max_elevation_m", "source_volume_m3", "part_area_m2", "path_length_m",
                          "path_drop_m", "slip_plane_dip_deg", "slip_plane_dip_azimuth_deg"})
        if (site.constraints.contains(k)) s[k] = site.constraints[k];
}

}  // namespace rockslide
