#include "stages/CalibrateUcsStage.hpp"

#include <cmath>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "dem/calibration/UcsCalibration.hpp"
#include "pipeline/AtomicFile.hpp"
#include "pipeline/Log.hpp"
#include "pipeline/StageContext.hpp"
#include "stages/BondOptions.hpp"

namespace rockslide {

void CalibrateUcsStage::declareOptions(OptionSet& o) const {
    o.add("particles", OptionType::Integer, "spheres in the sample (paper: 2145)").defaultValue(2145).min(50);
    o.add("height_m", OptionType::Number, "sample height").unit("m").defaultValue(4.0).min(0.0, true);
    o.add("diameter_m", OptionType::Number, "sample diameter").unit("m").defaultValue(2.0).min(0.0, true);
    o.add("radius_ratio", OptionType::Number, "Rmax / Rmin").unit("1").defaultValue(1.66).min(1.0);
    o.add("seed", OptionType::Integer, "packing seed").defaultValue(1).min(0);
    o.add("density", OptionType::Number, "particle density").unit("kg/m^3").defaultValue(2720.0).min(0.0, true);
    o.add("contact_normal_stiffness_n_per_m", OptionType::Number, "contact kn (Table 1: 2e8)").unit("N/m")
        .defaultValue(2e8).min(0.0, true);
    o.add("contact_shear_stiffness_n_per_m", OptionType::Number, "contact ks (Table 1: 2e8)").unit("N/m")
        .defaultValue(2e8).min(0.0, true);
    o.add("friction", OptionType::Number, "ball-ball friction (Table 1: 0.35)").unit("1").defaultValue(0.35).min(0.0);
    o.add("pb_radius_multiplier", OptionType::Number, "lambda (Table 1: 0.5)").unit("1").defaultValue(0.5)
        .min(0.0, true).max(1.0);
    o.add("pb_normal_stiffness_n_per_m3", OptionType::Number, "kn_bar (Table 1: 1.6e10)").unit("N/m^3")
        .defaultValue(1.6e10).min(0.0, true);
    o.add("pb_shear_stiffness_n_per_m3", OptionType::Number, "ks_bar (Table 1: 1.6e10)").unit("N/m^3")
        .defaultValue(1.6e10).min(0.0, true);
    o.add("pb_tensile_strength_pa", OptionType::Number, "sigma_c (Table 1: 2e7)").unit("Pa").defaultValue(2e7)
        .min(0.0, true);
    o.add("pb_shear_strength_pa", OptionType::Number, "tau_c (Table 1: 2e7)").unit("Pa").defaultValue(2e7)
        .min(0.0, true);
    o.add("strain_per_crossing", OptionType::Number,
          "loading rate: axial strain per bar-wave crossing of the sample (smaller = more quasi-static)")
        .unit("1").defaultValue(1e-4).min(1e-7).max(1e-3);
    o.add("calibrate", OptionType::Bool, "search micro-parameters matching the targets").defaultValue(true);
    o.add("target_youngs_modulus_pa", OptionType::Number, "lab E (limestone: 71.70 GPa)").unit("Pa")
        .defaultValue(71.70e9).min(0.0, true);
    o.add("target_poisson_ratio", OptionType::Number, "lab nu (0.21)").unit("1").defaultValue(0.21)
        .min(0.0, true).max(0.5);
    o.add("target_ucs_pa", OptionType::Number, "lab UCS (168 MPa)").unit("Pa").defaultValue(168e6).min(0.0, true);
    o.add("tolerance", OptionType::Number, "relative tolerance on each target").unit("1").defaultValue(0.05)
        .min(0.0, true).max(0.5);
    o.add("max_iterations", OptionType::Integer, "UCS runs the search may use").defaultValue(10).min(1);
}

namespace {

nlohmann::json resultJson(const dem::UcsSetup& s, const dem::UcsResult& r) {
    return {{"youngs_modulus_pa", r.youngsModulus},
            {"poisson_ratio", r.poissonRatio},
            {"ucs_pa", r.ucs},
            {"strain_at_peak", r.strainAtPeak},
            {"bonds", r.bonds},
            {"bonds_broken", r.bondsBroken},
            {"porosity", r.porosity},
            {"steps", r.steps},
            {"micro_parameters",
             {{"contact_normal_stiffness_n_per_m", s.contactNormalStiffness},
              {"contact_shear_stiffness_n_per_m", s.contactShearStiffness},
              {"pb_normal_stiffness_n_per_m3", s.bond.normalStiffness},
              {"pb_shear_stiffness_n_per_m3", s.bond.shearStiffness},
              {"pb_tensile_strength_pa", s.bond.tensileStrength},
              {"pb_shear_strength_pa", s.bond.shearStrength},
              {"pb_radius_multiplier", s.bond.radiusMultiplier},
              {"friction", s.friction}}}};
}

}  // namespace

void CalibrateUcsStage::run(StageContext& ctx) const {
    const Options& o = ctx.options();
    dem::UcsSetup s;
    s.particles = static_cast<int>(o.integer("particles"));
    s.height = o.number("height_m");
    s.diameter = o.number("diameter_m");
    s.radiusRatio = o.number("radius_ratio");
    s.seed = static_cast<std::uint64_t>(o.integer("seed"));
    s.density = o.number("density");
    s.contactNormalStiffness = o.number("contact_normal_stiffness_n_per_m");
    s.contactShearStiffness = o.number("contact_shear_stiffness_n_per_m");
    s.friction = o.number("friction");
    readParallelBondOptions(o, s.bond);
    s.strainPerCrossing = o.number("strain_per_crossing");
    s.threads = ctx.threads();
    dem::UcsTargets t;
    t.youngsModulus = o.number("target_youngs_modulus_pa");
    t.poissonRatio = o.number("target_poisson_ratio");
    t.ucs = o.number("target_ucs_pa");
    t.tolerance = o.number("tolerance");
    t.maxIterations = static_cast<int>(o.integer("max_iterations"));

    const int runs = o.flag("calibrate") ? t.maxIterations : 1;
    ctx.progress().begin("UCS tests", runs, "runs");
    const dem::UcsResult given = dem::UcsTest(s).run();
    log::info("calibrate.ucs: given micro-parameters: E {:.4g} GPa, nu {:.3f}, UCS {:.4g} MPa", given.youngsModulus / 1e9,
              given.poissonRatio, given.ucs / 1e6);
    nlohmann::json report = {
        {"given", resultJson(s, given)},
        {"paper_numerical_sample", {{"youngs_modulus_pa", 72.24e9}, {"poisson_ratio", 0.20}, {"ucs_pa", 171.07e6}}},
        {"lab_limestone", {{"youngs_modulus_pa", 71.70e9}, {"poisson_ratio", 0.21}, {"ucs_pa", 168.0e6}}},
        {"provenance", ctx.provenance().toJson()},
    };
    std::ostringstream csv;
    csv << "axial_strain,axial_stress_pa,lateral_strain\n";
    for (std::size_t k = 0; k < given.strain.size(); ++k)
        csv << given.strain[k] << ',' << given.stress[k] << ',' << given.lateralStrain[k] << '\n';
    writeFileAtomic(ctx.output("curve_given.csv"), csv.str());
    ctx.summary()["given_youngs_modulus_pa"] = given.youngsModulus;
    ctx.summary()["given_poisson_ratio"] = given.poissonRatio;
    ctx.summary()["given_ucs_pa"] = given.ucs;

    if (o.flag("calibrate")) {
        int done = 0;
        // The search starts from the given parameters (their first run is repeated: cheap
        // compared with the search, and keeps UcsCalibration self-contained).
        const auto iterations = dem::UcsCalibration(s, t).run([&](const dem::UcsIteration& it) {
            ctx.progress().update(++done);
            log::info("calibrate.ucs: iteration {}: E {:.4g} GPa, nu {:.3f}, UCS {:.4g} MPa", done,
                      it.result.youngsModulus / 1e9, it.result.poissonRatio, it.result.ucs / 1e6);
        });
        nlohmann::json list = nlohmann::json::array();
        for (const auto& it : iterations) list.push_back(resultJson(it.setup, it.result));
        const auto& best = iterations.back();
        report["iterations"] = list;
        report["calibrated"] = resultJson(best.setup, best.result);
        report["converged"] = best.withinTolerance;
        const auto& b = best.setup;
        std::string yaml = fmt::format(
            "# calibrate.ucs: micro-parameters reproducing E = {:.4g} GPa, nu = {:.3f}, UCS = {:.4g} MPa\n"
            "# (targets {:.4g} GPa, {:.3f}, {:.4g} MPa, tolerance {:.0f} %, {}converged) on a {} m x {} m\n"
            "# cylinder of {} spheres. Stiffnesses in N/m depend on the sphere size; the moduli\n"
            "# E_c = kn / (4 R) and E_bar_c = kn_bar (RA + RB) (paper eq. 5) carry over to other sizes.\n"
            "calibrate:\n  ucs:\n"
            "    contact_normal_stiffness_n_per_m: {:.6g}\n    contact_shear_stiffness_n_per_m: {:.6g}\n"
            "    pb_normal_stiffness_n_per_m3: {:.6g}\n    pb_shear_stiffness_n_per_m3: {:.6g}\n"
            "    pb_tensile_strength_pa: {:.6g}\n    pb_shear_strength_pa: {:.6g}\n"
            "    pb_radius_multiplier: {:.6g}\n    friction: {:.6g}\n    calibrate: false\n",
            best.result.youngsModulus / 1e9, best.result.poissonRatio, best.result.ucs / 1e6, t.youngsModulus / 1e9,
            t.poissonRatio, t.ucs / 1e6, 100 * t.tolerance, best.withinTolerance ? "" : "NOT ", s.height, s.diameter,
            s.particles, b.contactNormalStiffness, b.contactShearStiffness, b.bond.normalStiffness,
            b.bond.shearStiffness, b.bond.tensileStrength, b.bond.shearStrength, b.bond.radiusMultiplier, b.friction);
        writeFileAtomic(ctx.output("calibrated.yaml"), yaml);
        ctx.summary()["calibrated_youngs_modulus_pa"] = best.result.youngsModulus;
        ctx.summary()["calibrated_poisson_ratio"] = best.result.poissonRatio;
        ctx.summary()["calibrated_ucs_pa"] = best.result.ucs;
        ctx.summary()["converged"] = best.withinTolerance;
        ctx.summary()["iterations"] = iterations.size();
    }
    ctx.progress().end();
    writeFileAtomic(ctx.output("ucs.json"), report.dump(2));
}

}  // namespace rockslide
