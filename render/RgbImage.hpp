#pragma once
// An 8-bit RGB image held in memory, row 0 at the top (the way it reads on screen and in PNG).
// The render library's only image type in public headers, so callers never see VTK.
#include <cstdint>
#include <vector>

namespace rockslide {

struct RgbImage {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgb;  // width*height*3, row-major from the top row

    RgbImage() = default;
    RgbImage(int w, int h, std::uint8_t fill = 255)
        : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, fill) {}

    std::uint8_t* pixel(int x, int y) {
        return &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
    }
    const std::uint8_t* pixel(int x, int y) const {
        return &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
    }
    bool empty() const { return width == 0 || height == 0; }
};

}  // namespace rockslide
