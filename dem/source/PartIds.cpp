#include "dem/source/PartIds.hpp"

#include <algorithm>
#include <vector>

namespace rockslide::dem {

PartIdScan scanPartIds(std::span<const std::int32_t> ids) {
    PartIdScan scan;
    for (const std::int32_t p : ids) scan.parts = std::max(scan.parts, p);
    std::vector<char> seen(static_cast<std::size_t>(scan.parts) + 1, 0);
    for (const std::int32_t p : ids)
        if (p >= 1) seen[static_cast<std::size_t>(p)] = 1;
    for (std::int32_t p = 1; p <= scan.parts && scan.missing == 0; ++p)
        if (!seen[static_cast<std::size_t>(p)]) scan.missing = p;
    return scan;
}

}  // namespace rockslide::dem
