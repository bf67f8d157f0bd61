#pragma once
// Image comparison for the image-diff tests (after vtkTesting's regression images): a pixel
// counts as different when any channel differs by more than a threshold, and the comparison
// fails when more than a given percentage of pixels differ.
#include <string>

#include "render/RgbImage.hpp"

namespace rockslide {

struct ImageTolerance {
    int channelThreshold = 2;          // a channel difference above this marks the pixel different
    double maxDifferentPercent = 0.1;  // the comparison fails above this share of pixels (%)
};

struct ImageDifference {
    bool sameSize = false;
    long differentPixels = 0;
    double differentPercent = 100.0;
    int maxChannelDifference = 255;
    RgbImage diff;  // differing pixels in red over a faded copy of the test image
    bool within(const ImageTolerance& t) const {
        return sameSize && differentPercent <= t.maxDifferentPercent;
    }
};

ImageDifference compareImages(const RgbImage& test, const RgbImage& baseline, int channelThreshold);

// What a render went wrong looks like: one flat colour (black from a missing GL context,
// the background colour only from a camera looking at nothing).
struct ImageStats {
    double meanLuminance = 0;        // 0..255
    double distinctColourShare = 0;  // share of pixels that differ from the most common colour
    int distinctColours = 0;         // up to 4096 counted (12-bit quantised)
};
ImageStats imageStats(const RgbImage& image);

// Throws rockslide::Error naming `what` if the image is empty, uniformly coloured or almost
// all black: the signs of a failed off-screen render that still "succeeded".
void requireRendered(const RgbImage& image, const std::string& what);

}  // namespace rockslide
