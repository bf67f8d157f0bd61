#include "ensemble/Sweep.hpp"

#include <cctype>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "pipeline/Errors.hpp"

namespace rockslide {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmtNumber(double v) {
    if (!std::isfinite(v)) return "";
    return fmt::format("{:g}", v);
}

// A run name that is safe as a folder name: letters, digits, '-', '_', '.'.
std::string safeName(const std::string& s) {
    std::string out;
    for (char c : s)
        out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' || c == '+')
                   ? c
                   : '_';
    return out;
}

double numberField(const nlohmann::json& metrics, const std::string& field,
                   const std::string& run) {
    if (!metrics.contains(field) || !metrics[field].is_number())
        throw Error(fmt::format("run '{}': metrics.json has no number '{}'", run, field));
    return metrics[field].get<double>();
}

}  // namespace

SweepSpec parseSweepSpec(const std::string& text, const std::filesystem::path& file) {
    const std::string f = file.string();
    YAML::Node root;
    try {
        root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
        throw ConfigError(f, "", std::string("not valid YAML: ") + e.what());
    }
    const YAML::Node sweep = root["sweep"] ? root["sweep"] : root;
    SweepSpec spec;
    spec.file = std::filesystem::absolute(file);
    auto need = [&](const YAML::Node& n, const std::string& key) {
        if (!n[key]) throw ConfigError(f, "sweep." + key, "is missing");
        return n[key];
    };
    try {
        const std::filesystem::path base = need(sweep, "base_config").as<std::string>();
        spec.baseConfig = base.is_absolute() ? base : spec.file.parent_path() / base;
        if (sweep["run_prefix"]) spec.runPrefix = sweep["run_prefix"].as<std::string>();
        if (sweep["runout_field"]) spec.runoutField = sweep["runout_field"].as<std::string>();
        if (sweep["fall_height_field"])
            spec.fallHeightField = sweep["fall_height_field"].as<std::string>();
        if (sweep["field_runout_m"]) spec.fieldRunout = sweep["field_runout_m"].as<double>();
        if (sweep["field_fall_height_m"])
            spec.fieldFallHeight = sweep["field_fall_height_m"].as<double>();
        if (sweep["set"])
            for (const auto& kv : sweep["set"])
                spec.baseOverrides.push_back(kv.first.as<std::string>() + "=" +
                                             YAML::Dump(kv.second));
        const YAML::Node groups = need(sweep, "groups");
        if (!groups.IsSequence() || groups.size() == 0)
            throw ConfigError(f, "sweep.groups", "must be a non-empty list");
        for (std::size_t g = 0; g < groups.size(); ++g) {
            const YAML::Node n = groups[g];
            const std::string at = fmt::format("sweep.groups[{}]", g);
            SweepGroup group;
            if (!n["parameter"]) throw ConfigError(f, at + ".parameter", "is missing");
            group.parameter = n["parameter"].as<std::string>();
            if (n["key"]) group.keys.push_back(n["key"].as<std::string>());
            if (n["keys"])
                for (const auto& k : n["keys"]) group.keys.push_back(k.as<std::string>());
            if (group.keys.empty())
                throw ConfigError(f, at + ".key", "is missing",
                                  "name the config key(s) the value is set to");
            group.unit = n["unit"] ? n["unit"].as<std::string>() : "";
            group.displayUnit =
                n["display_unit"] ? n["display_unit"].as<std::string>() : group.unit;
            group.displayScale = n["display_scale"] ? n["display_scale"].as<double>() : 1.0;
            group.trend = n["trend"] ? n["trend"].as<std::string>() : "";
            if (!group.trend.empty() && group.trend != "decreasing" && group.trend != "increasing")
                throw ConfigError(f, at + ".trend", "must be 'decreasing' or 'increasing'");
            if (!n["variants"] || !n["variants"].IsSequence() || n["variants"].size() == 0)
                throw ConfigError(
                    f, at + ".variants",
                    "must be a non-empty list of {value, paper_runout_m, paper_fall_height_m}");
            for (std::size_t v = 0; v < n["variants"].size(); ++v) {
                const YAML::Node vn = n["variants"][v];
                SweepVariant var;
                if (!vn["value"])
                    throw ConfigError(f, fmt::format("{}.variants[{}].value", at, v), "is missing");
                var.value = vn["value"].as<double>();
                var.paperRunout = vn["paper_runout_m"] ? vn["paper_runout_m"].as<double>() : kNaN;
                var.paperFallHeight =
                    vn["paper_fall_height_m"] ? vn["paper_fall_height_m"].as<double>() : kNaN;
                group.variants.push_back(var);
            }
            spec.groups.push_back(std::move(group));
        }
    } catch (const YAML::Exception& e) {
        throw ConfigError(f, "sweep", std::string("bad value: ") + e.what());
    }
    return spec;
}

SweepResult runSweep(const SweepSpec& spec, const MetricBatch& metrics) {
    SweepResult result;
    result.fieldRunout = spec.fieldRunout;
    result.fieldFallHeight = spec.fieldFallHeight;
    result.runoutField = spec.runoutField;
    result.fallHeightField = spec.fallHeightField;
    std::vector<MetricRequest> requests;
    for (const auto& group : spec.groups)
        for (const auto& v : group.variants) {
            SweepRow row;
            row.parameter = group.parameter;
            row.displayUnit = group.displayUnit;
            row.value = v.value;
            row.displayValue = v.value * group.displayScale;
            row.paperRunout = v.paperRunout;
            row.paperFallHeight = v.paperFallHeight;
            row.runName = safeName(fmt::format("{}-{}-{}", spec.runPrefix, group.parameter,
                                               fmtNumber(row.displayValue)));
            std::vector<std::string> overrides = spec.baseOverrides;
            for (const auto& key : group.keys)
                overrides.push_back(fmt::format("{}={:.17g}", key, v.value));
            requests.push_back({overrides, row.runName});
            result.rows.push_back(row);
        }
    const std::vector<nlohmann::json> all = metrics(requests);
    if (all.size() != requests.size())
        throw Error(fmt::format("sweep: {} results for {} variants", all.size(), requests.size()));
    std::size_t at = 0;
    for (const auto& group : spec.groups) {
        std::vector<double> runouts;
        for (std::size_t k = 0; k < group.variants.size(); ++k, ++at) {
            SweepRow& row = result.rows[at];
            const nlohmann::json& m = all[at];
            row.runout = numberField(m, spec.runoutField, row.runName);
            row.fallHeight = numberField(m, spec.fallHeightField, row.runName);
            row.wallTime = m.contains("wall_time_s") && m["wall_time_s"].is_number()
                               ? m["wall_time_s"].get<double>()
                               : kNaN;
            runouts.push_back(row.runout);
        }
        if (group.trend.empty() || runouts.size() < 2) continue;
        TrendCheck t;
        t.parameter = group.parameter;
        t.expected = group.trend;
        t.holds = true;
        for (std::size_t k = 0; k + 1 < runouts.size(); ++k) {
            const bool ok = group.trend == "decreasing" ? runouts[k + 1] < runouts[k]
                                                        : runouts[k + 1] > runouts[k];
            t.holds = t.holds && ok;
        }
        for (std::size_t k = 0; k < runouts.size(); ++k)
            t.detail += (k ? " -> " : "") + fmt::format("{:.0f}", runouts[k]);
        t.detail += " m";
        result.trends.push_back(t);
    }
    return result;
}

SweepResult runSweep(const SweepSpec& spec, const MetricFunction& metrics) {
    return runSweep(spec, serialMetricBatch(metrics));
}

MetricBatch serialMetricBatch(MetricFunction metrics) {
    return [metrics = std::move(metrics)](const std::vector<MetricRequest>& list) {
        std::vector<nlohmann::json> out;
        for (const auto& r : list) out.push_back(metrics(r.overrides, r.runName));
        return out;
    };
}

std::string table4Csv(const SweepResult& r) {
    std::string out = "parameter,value,runout_m,fall_height_m,paper_runout_m,paper_fall_height_m\n";
    for (const auto& row : r.rows)
        out += fmt::format("\"{}\",{},{:.1f},{:.1f},{},{}\n", row.parameter, fmtNumber(row.value),
                           row.runout, row.fallHeight, fmtNumber(row.paperRunout),
                           fmtNumber(row.paperFallHeight));
    return out;
}

std::string table4Markdown(const SweepResult& r) {
    std::string out =
        "# Table 4 reproduction: run-out distance and fall height\n\n"
        "Run-out and fall height are the fields `" +
        r.runoutField + "` and `" + r.fallHeightField +
        "` of each run's analyse/metrics.json.\n\n"
        "| parameter | value | run-out (m) | fall height (m) | paper run-out (m) | paper fall "
        "height (m) | "
        "run-out difference (m) | wall time (s) |\n|---|---|---|---|---|---|---|---|\n";
    std::string last;
    for (const auto& row : r.rows) {
        const std::string name = row.parameter == last ? "" : row.parameter;
        last = row.parameter;
        const double diff = row.runout - row.paperRunout;
        // A dimensionless value carries no unit; a variant equal to an earlier one (the best fit
        // appears in every group) reuses its stages and takes no time of its own.
        const std::string unit = row.displayUnit == "1" ? "" : " " + row.displayUnit;
        const std::string wall = !std::isfinite(row.wallTime) ? ""
                                 : row.wallTime < 1.0     ? "shared (same run as above)"
                                                          : fmt::format("{:.0f}", row.wallTime);
        out += fmt::format("| {} | {}{} | {:.0f} | {:.0f} | {} | {} | {} | {} |\n", name,
                           fmtNumber(row.displayValue), unit, row.runout, row.fallHeight,
                           fmtNumber(row.paperRunout), fmtNumber(row.paperFallHeight),
                           std::isfinite(diff) ? fmt::format("{:+.0f}", diff) : "", wall);
    }
    out += fmt::format("| field (Huang 2010) | | | | {} | {} | | |\n\n", fmtNumber(r.fieldRunout),
                       fmtNumber(r.fieldFallHeight));
    out += "## Trends (run-out against the swept value)\n\n";
    if (r.trends.empty()) out += "No trend was requested.\n";
    for (const auto& t : r.trends)
        out += fmt::format("- {}: expected {}, {} ({})\n", t.parameter, t.expected,
                           t.holds ? "**holds**" : "**does not hold**", t.detail);
    return out;
}

BackAnalysisResult backAnalyse(const BackAnalysisOptions& o, const MetricBatch& metrics) {
    if (!(o.lower < o.upper) || o.lower < 0)
        throw Error(fmt::format(
            "backanalyse: the friction bracket [{}, {}] must satisfy 0 <= lower < upper", o.lower,
            o.upper));
    if (o.batch < 1) throw Error(fmt::format("backanalyse: the batch must be >= 1 (got {})", o.batch));
    BackAnalysisResult result;
    result.targetRunout = o.targetRunout;
    result.batch = o.batch;
    const BatchFunction f = [&](const std::vector<double>& mus) {
        std::vector<MetricRequest> requests;
        for (double mu : mus) {
            std::vector<std::string> overrides = o.baseOverrides;
            for (const auto& key : o.keys) overrides.push_back(fmt::format("{}={:.17g}", key, mu));
            // Seven decimals: the points of one round are at least frictionTolerance / 2 apart.
            requests.push_back({overrides, safeName(fmt::format("{}-mu{:.7f}", o.runPrefix, mu))});
        }
        const std::vector<nlohmann::json> all = metrics(requests);
        if (all.size() != requests.size())
            throw Error(fmt::format("backanalyse: {} results for {} runs", all.size(), requests.size()));
        std::vector<double> errors;
        for (std::size_t i = 0; i < mus.size(); ++i) {
            const double runout = numberField(all[i], o.runoutField, requests[i].runName);
            result.runs.emplace_back(mus[i], runout);
            errors.push_back(runout - o.targetRunout);
        }
        return errors;
    };
    result.root = batchedRoot(f, o.lower, o.upper, o.batch, o.frictionTolerance, o.runoutTolerance, o.maxRuns);
    result.friction = result.root.x;
    result.error = result.root.fx;
    result.runout = o.targetRunout + result.root.fx;
    result.converged = result.root.converged;
    return result;
}

BackAnalysisResult backAnalyse(const BackAnalysisOptions& o, const MetricFunction& metrics) {
    return backAnalyse(o, serialMetricBatch(metrics));
}

nlohmann::json BackAnalysisResult::toJson() const {
    nlohmann::json runsJson = nlohmann::json::array();
    for (const auto& [mu, l] : runs) runsJson.push_back({{"wall_friction", mu}, {"runout_m", l}});
    return {{"target_runout_m", targetRunout}, {"wall_friction", friction}, {"runout_m", runout},
            {"runout_error_m", error},         {"converged", converged},    {"runs", runsJson},
            {"rounds", root.rounds},           {"batch", batch}};
}

std::string BackAnalysisResult::markdown() const {
    std::string out = fmt::format(
        "# Back-analysis of the wall friction\n\nTarget run-out {:.0f} m. Found wall friction "
        "{:.4f}, "
        "run-out {:.0f} m (error {:+.0f} m), {} after {} pipeline runs in {} rounds of up to {}.\n\n| run | wall friction | "
        "run-out (m) |\n"
        "|---|---|---|\n",
        targetRunout, friction, runout, error, converged ? "converged" : "NOT converged",
        runs.size(), root.rounds, batch);
    for (std::size_t k = 0; k < runs.size(); ++k)
        out += fmt::format("| {} | {:.4f} | {:.0f} |\n", k + 1, runs[k].first, runs[k].second);
    return out;
}

}  // namespace rockslide
