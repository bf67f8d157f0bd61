#pragma once
// PNG output with provenance in tEXt chunks, written atomically (temp file in the same folder,
// then rename), and PNG input for the image-diff tests.
#include <filesystem>
#include <map>
#include <string>

#include "render/RgbImage.hpp"

namespace rockslide {

// Writes `image` to `path`; every `text` entry becomes a PNG text chunk (key, value).
// Throws IoError naming the file when it cannot be written.
void writePng(const std::filesystem::path& path, const RgbImage& image,
              const std::map<std::string, std::string>& text = {});

// Reads an 8-bit RGB or RGBA PNG (alpha dropped). Throws IoError when the file is missing,
// not a PNG or truncated.
RgbImage readPng(const std::filesystem::path& path);

// The text chunks of a PNG file (key -> value); for checking provenance. Throws IoError.
std::map<std::string, std::string> readPngText(const std::filesystem::path& path);

}  // namespace rockslide
