#include "pipeline/Registry.hpp"

#include "pipeline/Errors.hpp"

namespace rockslide {

void Validator::fail(const std::string& key, const std::string& message, const std::string& fix) {
    m_failures.push_back({key, message, fix});
}

void Registry::add(std::unique_ptr<Stage> stage) {
    if (find(stage->name())) throw Error("stage registered twice: " + stage->name());
    m_stages.push_back(std::move(stage));
}

const Stage* Registry::find(const std::string& name) const {
    for (const auto& s : m_stages)
        if (s->name() == name) return s.get();
    return nullptr;
}

const Stage& Registry::get(const std::string& name) const {
    if (const Stage* s = find(name)) return *s;
    std::string known;
    for (const auto& s : m_stages) known += (known.empty() ? "" : ", ") + s->name();
    throw Error("unknown stage '" + name + "' (known stages: " + known + ")");
}

std::vector<const Stage*> Registry::all() const {
    std::vector<const Stage*> out;
    for (const auto& s : m_stages) out.push_back(s.get());
    return out;
}

}  // namespace rockslide
