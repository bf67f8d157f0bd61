#pragma once
// Source parts are numbered 1..P without gaps: a run, its outputs and its figures index them so.
// One rule for the cells of a source grid (SourceGrid::check) and the particles of a packed
// source (run/RunMetrics.hpp's sourcePartCount).
#include <cstdint>
#include <span>

namespace rockslide::dem {

struct PartIdScan {
    std::int32_t parts = 0;    // P: the largest id (0 when no id is >= 1)
    std::int32_t missing = 0;  // the first of 1..P that no entry holds; 0 when none is missing
};

// Entries below 1 (outside the source) are passed over.
PartIdScan scanPartIds(std::span<const std::int32_t> ids);

}  // namespace rockslide::dem
