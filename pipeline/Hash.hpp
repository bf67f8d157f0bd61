#pragma once
// SHA-256 (FIPS 180-4) for stage keys and file content hashes.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace rockslide {

class Sha256 {
public:
    Sha256();
    void update(const void* data, std::size_t size);
    void update(std::string_view s) { update(s.data(), s.size()); }
    std::string hexDigest();  // finalises

private:
    void block(const std::uint8_t* p);
    std::uint32_t m_h[8];
    std::uint8_t m_buf[64];
    std::size_t m_bufLen = 0;
    std::uint64_t m_total = 0;
};

std::string sha256Hex(std::string_view data);
std::string sha256File(const std::filesystem::path& path);  // throws IoError

}  // namespace rockslide
