#pragma once
// The explicit list of stages (no static-initialiser registration): stages/StageList.cpp
// fills it in one place.
#include <memory>
#include <string>
#include <vector>

#include "pipeline/Stage.hpp"

namespace rockslide {

class Registry {
public:
    void add(std::unique_ptr<Stage> stage);
    const Stage* find(const std::string& name) const;
    const Stage& get(const std::string& name) const;  // throws Error listing the known names
    std::vector<const Stage*> all() const;

private:
    std::vector<std::unique_ptr<Stage>> m_stages;
};

}  // namespace rockslide
