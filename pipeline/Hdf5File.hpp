#pragma once
// A small HDF5 wrapper (HDF5 types stay out of this header). Datasets are written whole, with
// optional gzip, row-major with the given dimensions; attributes hold provenance and units.
// Paths are HDF5 paths: "mesh/vertices"; missing parent groups are created.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace rockslide {

struct Provenance;

class Hdf5File {
public:
    enum class Mode { Create, ReadOnly, ReadWrite };
    Hdf5File(const std::filesystem::path& path, Mode mode);  // throws IoError
    ~Hdf5File();
    Hdf5File(Hdf5File&&) noexcept;
    Hdf5File& operator=(Hdf5File&&) noexcept;

    void createGroup(const std::string& path);
    bool exists(const std::string& path) const;

    void write(const std::string& path, const std::vector<double>& data, std::vector<std::uint64_t> dims = {});
    void write(const std::string& path, const std::vector<float>& data, std::vector<std::uint64_t> dims = {});
    void write(const std::string& path, const std::vector<std::int32_t>& data, std::vector<std::uint64_t> dims = {});
    void write(const std::string& path, const std::vector<std::int64_t>& data, std::vector<std::uint64_t> dims = {});
    void write(const std::string& path, const std::vector<std::uint8_t>& data, std::vector<std::uint64_t> dims = {});

    std::vector<double> readDoubles(const std::string& path) const;
    std::vector<float> readFloats(const std::string& path) const;
    std::vector<std::int32_t> readInts(const std::string& path) const;
    std::vector<std::int64_t> readInt64s(const std::string& path) const;
    std::vector<std::uint8_t> readBytes(const std::string& path) const;
    std::vector<std::uint64_t> dims(const std::string& path) const;
    std::vector<std::string> children(const std::string& group) const;

    // Attributes on a group or dataset ("/" is the file's root).
    void setAttribute(const std::string& path, const std::string& name, const std::string& value);
    void setAttribute(const std::string& path, const std::string& name, double value);
    void setAttribute(const std::string& path, const std::string& name, std::int64_t value);
    std::string stringAttribute(const std::string& path, const std::string& name) const;
    double numberAttribute(const std::string& path, const std::string& name) const;
    bool hasAttribute(const std::string& path, const std::string& name) const;
    // Writes every provenance field as a string attribute on the root group.
    void stampProvenance(const Provenance& p);

    const std::filesystem::path& path() const { return m_path; }

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
    std::filesystem::path m_path;
};

}  // namespace rockslide
