#include "render/PngFile.hpp"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>

#include <unistd.h>
#include <array>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

#include "pipeline/Errors.hpp"

namespace rockslide {

namespace {

// PNG text keywords are 1..79 Latin-1 characters; longer keys would be rejected by libpng.
std::string pngKey(const std::string& key) {
    return key.substr(0, 79);
}

bool isPng(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    unsigned char sig[8] = {};
    in.read(reinterpret_cast<char*>(sig), 8);
    static const unsigned char expected[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    return in.gcount() == 8 && std::memcmp(sig, expected, 8) == 0;
}

std::uint32_t crc32(const unsigned char* data, std::size_t n, std::uint32_t crc = 0xffffffffu) {
    static const auto table = [] {
        std::array<std::uint32_t, 256> t{};
        for (std::uint32_t i = 0; i < 256; ++i) {
            std::uint32_t c = i;
            for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xedb88320u ^ (c >> 1) : c >> 1;
            t[i] = c;
        }
        return t;
    }();
    for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ data[i]) & 0xff] ^ (crc >> 8);
    return crc;
}

std::uint32_t be32(const unsigned char* p) {
    return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) |
           std::uint32_t(p[3]);
}

// Walks every chunk and checks its CRC (PNG spec, section 5.3), so a truncated or damaged file
// is reported here: libpng inside VTK would abort the process on it instead.
// Returns the tEXt chunks.
std::map<std::string, std::string> validatePng(const std::filesystem::path& path) {
    if (!std::filesystem::exists(path)) throw IoError(path.string(), "no such PNG file");
    if (!isPng(path)) throw IoError(path.string(), "not a PNG file (bad signature)");
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
    std::size_t pos = 8;
    std::map<std::string, std::string> text;
    bool sawHeader = false;
    while (true) {
        if (pos + 12 > bytes.size()) throw IoError(path.string(), "truncated PNG (no IEND chunk)");
        const std::uint32_t len = be32(b + pos);
        if (len > bytes.size() - pos - 12) throw IoError(path.string(), "truncated PNG chunk");
        const std::string type(bytes, pos + 4, 4);
        if (crc32(b + pos + 4, len + 4) ^ 0xffffffffu ^ be32(b + pos + 8 + len))
            throw IoError(path.string(), "damaged PNG: CRC mismatch in chunk " + type);
        if (!sawHeader && type != "IHDR")
            throw IoError(path.string(), "PNG does not start with IHDR");
        sawHeader = true;
        if (type == "tEXt") {
            const std::string body(bytes, pos + 8, len);
            const auto nul = body.find('\0');
            if (nul != std::string::npos) text[body.substr(0, nul)] = body.substr(nul + 1);
        }
        pos += 12 + len;
        if (type == "IEND") break;
    }
    return text;
}

}  // namespace

void writePng(const std::filesystem::path& path, const RgbImage& image,
              const std::map<std::string, std::string>& text) {
    if (image.empty() ||
        image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
        throw IoError(path.string(), "refusing to write an empty or malformed image");
    vtkNew<vtkImageData> data;
    data->SetDimensions(image.width, image.height, 1);
    data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* dst = static_cast<unsigned char*>(data->GetScalarPointer());
    for (int y = 0; y < image.height; ++y)
        std::memcpy(dst + static_cast<std::size_t>(image.height - 1 - y) * image.width * 3,
                    image.pixel(0, y), static_cast<std::size_t>(image.width) * 3);

    std::error_code ec;
    if (!path.parent_path().empty()) std::filesystem::create_directories(path.parent_path(), ec);
    // Temporary name in the same folder, so the final rename is atomic.
    std::string tempName = ".";
    tempName.append(path.filename().string()).append(".tmp").append(std::to_string(::getpid()));
    const auto temp = path.parent_path() / tempName;
    vtkNew<vtkPNGWriter> writer;
    writer->SetInputData(data);
    writer->SetFileName(temp.string().c_str());
    writer->SetCompressionLevel(6);
    for (const auto& [k, v] : text) writer->AddText(pngKey(k).c_str(), v.c_str());
    writer->Write();
    if (writer->GetErrorCode() != 0 || !std::filesystem::exists(temp)) {
        std::filesystem::remove(temp, ec);
        throw IoError(path.string(), "vtkPNGWriter could not write the image",
                      "check that the folder exists and is writable");
    }
    std::filesystem::rename(temp, path, ec);
    if (ec) {
        std::filesystem::remove(temp, ec);
        throw IoError(path.string(), "could not rename the finished PNG into place");
    }
}

RgbImage readPng(const std::filesystem::path& path) {
    validatePng(path);
    vtkNew<vtkPNGReader> reader;
    reader->SetFileName(path.string().c_str());
    reader->Update();
    vtkImageData* img = reader->GetOutput();
    int dims[3] = {0, 0, 0};
    img->GetDimensions(dims);
    auto* scalars = img->GetPointData() ? img->GetPointData()->GetScalars() : nullptr;
    if (reader->GetErrorCode() != 0 || !scalars || dims[0] <= 0 || dims[1] <= 0 ||
        scalars->GetDataType() != VTK_UNSIGNED_CHAR ||
        scalars->GetNumberOfTuples() != static_cast<vtkIdType>(dims[0]) * dims[1])
        throw IoError(path.string(), "the PNG could not be decoded (truncated or not 8-bit)");
    const int nc = scalars->GetNumberOfComponents();
    auto* src = static_cast<unsigned char*>(scalars->GetVoidPointer(0));
    RgbImage out(dims[0], dims[1]);
    for (int y = 0; y < dims[1]; ++y)
        for (int x = 0; x < dims[0]; ++x) {
            const unsigned char* s = src + (static_cast<std::size_t>(y) * dims[0] + x) * nc;
            unsigned char* d = out.pixel(x, dims[1] - 1 - y);
            if (nc >= 3) {
                d[0] = s[0];
                d[1] = s[1];
                d[2] = s[2];
            } else {
                d[0] = d[1] = d[2] = s[0];
            }
        }
    return out;
}

std::map<std::string, std::string> readPngText(const std::filesystem::path& path) {
    return validatePng(path);
}

}  // namespace rockslide
