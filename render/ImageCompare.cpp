#include "render/ImageCompare.hpp"

#include <algorithm>
#include <cstdlib>
#include <unordered_map>

#include "pipeline/Errors.hpp"

namespace rockslide {

ImageDifference compareImages(const RgbImage& test, const RgbImage& baseline,
                              int channelThreshold) {
    ImageDifference d;
    d.sameSize = test.width == baseline.width && test.height == baseline.height && !test.empty();
    if (!d.sameSize) {
        d.diff = test;
        return d;
    }
    d.diff = RgbImage(test.width, test.height);
    d.maxChannelDifference = 0;
    for (int y = 0; y < test.height; ++y)
        for (int x = 0; x < test.width; ++x) {
            const auto* a = test.pixel(x, y);
            const auto* b = baseline.pixel(x, y);
            int m = 0;
            for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(int(a[c]) - int(b[c])));
            d.maxChannelDifference = std::max(d.maxChannelDifference, m);
            auto* o = d.diff.pixel(x, y);
            if (m > channelThreshold) {
                ++d.differentPixels;
                o[0] = 255;
                o[1] = 0;
                o[2] = 0;
            } else {
                // A faded grey copy, so the red marks can be placed in the figure.
                const int lum = (a[0] * 3 + a[1] * 6 + a[2]) / 10;
                const auto v = static_cast<std::uint8_t>(255 - (255 - lum) / 4);
                o[0] = o[1] = o[2] = v;
            }
        }
    d.differentPercent = 100.0 * double(d.differentPixels) / (double(test.width) * test.height);
    return d;
}

ImageStats imageStats(const RgbImage& image) {
    ImageStats s;
    if (image.empty()) return s;
    std::unordered_map<int, long> counts;
    double lum = 0;
    const long n = long(image.width) * image.height;
    for (long i = 0; i < n; ++i) {
        const auto* p = &image.rgb[static_cast<std::size_t>(i) * 3];
        lum += 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
        const int key = ((p[0] >> 4) << 8) | ((p[1] >> 4) << 4) | (p[2] >> 4);
        ++counts[key];
    }
    long most = 0;
    for (const auto& [k, c] : counts) most = std::max(most, c);
    s.meanLuminance = lum / double(n);
    s.distinctColours = int(counts.size());
    s.distinctColourShare = 1.0 - double(most) / double(n);
    return s;
}

void requireRendered(const RgbImage& image, const std::string& what) {
    if (image.empty()) throw Error(what + ": the render produced an empty image");
    const ImageStats s = imageStats(image);
    if (s.meanLuminance < 8.0)
        throw Error(what + ": the render is black (mean luminance " +
                    std::to_string(s.meanLuminance) +
                    "): GL did not draw; check the OSMesa link order (see render/OsMesaShim.cpp)");
    // A figure has axes, text and data: far more than a flat background.
    if (s.distinctColours < 3 || s.distinctColourShare < 0.001)
        throw Error(what + ": the render is a single flat colour (nothing was drawn in view)");
}

}  // namespace rockslide
