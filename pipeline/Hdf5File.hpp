#pragma once
// A small HDF5 wrapper (HDF5 types stay out of this header). Datasets are written whole, with
// optional gzip, row-major with the given dimensions; attributes hold provenance and units.
// Paths are HDF5 paths: "mesh/vertices"; missing parent groups are created.
//
// Every dataset is written with its units and a one-line description, stored as its `units` and
// `description` attributes: a file is readable without the code that wrote it, and
// docs/contracts.yaml (checked against real outputs by a test) lists them all. Units are SI
// ("m", "m/s", "J", "s"); "1" marks pure numbers, counts, indices and codes. Neither may be empty.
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

    // Writes (or replaces) a dataset with its `units` and `description` attributes; dims default
    // to {data.size()}. Throws IoError if the values do not fill dims, or if units or description
    // is empty.
    void write(const std::string& path, const std::vector<double>& data, const std::string& units,
               const std::string& description, std::vector<std::uint64_t> dims = {});
    void write(const std::string& path, const std::vector<float>& data, const std::string& units,
               const std::string& description, std::vector<std::uint64_t> dims = {});
    void write(const std::string& path, const std::vector<std::int32_t>& data, const std::string& units,
               const std::string& description, std::vector<std::uint64_t> dims = {});
    void write(const std::string& path, const std::vector<std::int64_t>& data, const std::string& units,
               const std::string& description, std::vector<std::uint64_t> dims = {});
    void write(const std::string& path, const std::vector<std::uint8_t>& data, const std::string& units,
               const std::string& description, std::vector<std::uint64_t> dims = {});

    std::vector<double> readDoubles(const std::string& path) const;
    std::vector<float> readFloats(const std::string& path) const;
    std::vector<std::int32_t> readInts(const std::string& path) const;
    std::vector<std::int64_t> readInt64s(const std::string& path) const;
    std::vector<std::uint8_t> readBytes(const std::string& path) const;
    std::vector<std::uint64_t> dims(const std::string& path) const;
    std::vector<std::string> children(const std::string& group) const;
    // Every dataset's path ("/mesh/vertices"), depth first in name order.
    std::vector<std::string> datasetPaths() const;
    // A dataset's element type: "float64", "float32", "int32", "int64", "uint8" (or "other").
    std::string dataType(const std::string& path) const;

    // Attributes on a group or dataset ("/" is the file's root).
    void setAttribute(const std::string& path, const std::string& name, const std::string& value);
    void setAttribute(const std::string& path, const std::string& name, double value);
    void setAttribute(const std::string& path, const std::string& name, std::int64_t value);
    std::string stringAttribute(const std::string& path, const std::string& name) const;
    double numberAttribute(const std::string& path, const std::string& name) const;
    bool hasAttribute(const std::string& path, const std::string& name) const;
    std::vector<std::string> attributeNames(const std::string& path) const;  // in name order
    // Writes every provenance field as a string attribute on the root group.
    void stampProvenance(const Provenance& p);

    const std::filesystem::path& path() const { return m_path; }

private:
    template <typename T>
    void writeDocumented(const std::string& path, const std::vector<T>& data, const std::string& units,
                         const std::string& description, std::vector<std::uint64_t> dims);
    struct Impl;
    std::unique_ptr<Impl> m_impl;
    std::filesystem::path m_path;
};

}  // namespace rockslide
