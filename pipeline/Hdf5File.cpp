#include "pipeline/Hdf5File.hpp"

#include <hdf5.h>

#include <fmt/format.h>

#include "pipeline/Errors.hpp"
#include "pipeline/Provenance.hpp"

namespace rockslide {
namespace {

// Closes an HDF5 handle on scope exit.
class Handle {
public:
    Handle(hid_t id, herr_t (*close)(hid_t)) : m_id(id), m_close(close) {}
    ~Handle() {
        if (m_id >= 0) m_close(m_id);
    }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    hid_t get() const { return m_id; }
    bool ok() const { return m_id >= 0; }

private:
    hid_t m_id;
    herr_t (*m_close)(hid_t);
};

template <typename T>
hid_t memType();
template <> hid_t memType<double>() { return H5T_NATIVE_DOUBLE; }
template <> hid_t memType<float>() { return H5T_NATIVE_FLOAT; }
template <> hid_t memType<std::int32_t>() { return H5T_NATIVE_INT32; }
template <> hid_t memType<std::int64_t>() { return H5T_NATIVE_INT64; }
template <> hid_t memType<std::uint8_t>() { return H5T_NATIVE_UINT8; }

std::string parentOf(const std::string& path) {
    const auto pos = path.find_last_of('/');
    if (pos == std::string::npos || pos == 0) return "/";
    return path.substr(0, pos);
}

}  // namespace

struct Hdf5File::Impl {
    hid_t file = -1;
    std::string name;

    [[noreturn]] void fail(const std::string& what) const {
        throw IoError(name, what);
    }

    bool linkExists(const std::string& path) const {
        if (path == "/" || path.empty()) return true;
        // Walk the path: H5Lexists fails on a missing intermediate group.
        std::string sofar;
        std::size_t start = path[0] == '/' ? 1 : 0;
        while (start <= path.size()) {
            const auto end = path.find('/', start);
            sofar += "/" + path.substr(start, end == std::string::npos ? std::string::npos : end - start);
            if (H5Lexists(file, sofar.c_str(), H5P_DEFAULT) <= 0) return false;
            if (end == std::string::npos) break;
            start = end + 1;
        }
        return true;
    }

    void ensureGroup(const std::string& path) {
        if (path == "/" || path.empty()) return;
        if (linkExists(path)) return;
        ensureGroup(parentOf(path));
        Handle g(H5Gcreate2(file, path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
        if (!g.ok()) fail("cannot create group " + path);
    }

    template <typename T>
    void write(const std::string& path, const std::vector<T>& data, std::vector<std::uint64_t> dims) {
        if (dims.empty()) dims = {data.size()};
        std::uint64_t n = 1;
        for (auto d : dims) n *= d;
        if (n != data.size())
            fail(fmt::format("dataset {}: {} values do not fill the given shape", path, data.size()));
        ensureGroup(parentOf(path));
        if (linkExists(path) && H5Ldelete(file, path.c_str(), H5P_DEFAULT) < 0)
            fail("cannot replace dataset " + path);
        std::vector<hsize_t> hd(dims.begin(), dims.end());
        Handle space(H5Screate_simple(static_cast<int>(hd.size()), hd.data(), nullptr), H5Sclose);
        Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
        // Chunked + gzip for larger datasets: snapshots compress well and stay readable anywhere.
        if (n >= 4096) {
            std::vector<hsize_t> chunk = hd;
            hsize_t total = 1;
            for (auto& c : chunk) total *= std::max<hsize_t>(c, 1);
            // Chunk along the first axis so one chunk holds about 64k values.
            if (!chunk.empty() && total > 65536) {
                hsize_t rest = total / std::max<hsize_t>(chunk[0], 1);
                chunk[0] = std::max<hsize_t>(1, 65536 / std::max<hsize_t>(rest, 1));
                for (std::size_t i = 1; i < chunk.size() && rest > 65536; ++i) {
                    chunk[i] = std::max<hsize_t>(1, chunk[i] / 2);
                }
            }
            for (auto& c : chunk) c = std::max<hsize_t>(c, 1);
            H5Pset_chunk(plist.get(), static_cast<int>(chunk.size()), chunk.data());
            H5Pset_deflate(plist.get(), 4);
        }
        Handle ds(H5Dcreate2(file, path.c_str(), memType<T>(), space.get(), H5P_DEFAULT, plist.get(),
                             H5P_DEFAULT),
                  H5Dclose);
        if (!ds.ok()) fail("cannot create dataset " + path);
        if (n > 0 && H5Dwrite(ds.get(), memType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
            fail("cannot write dataset " + path);
    }

    template <typename T>
    std::vector<T> read(const std::string& path) const {
        if (!linkExists(path)) fail("no dataset " + path);
        Handle ds(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
        if (!ds.ok()) fail("cannot open dataset " + path);
        Handle space(H5Dget_space(ds.get()), H5Sclose);
        const hssize_t n = H5Sget_simple_extent_npoints(space.get());
        std::vector<T> out(static_cast<std::size_t>(n));
        if (n > 0 && H5Dread(ds.get(), memType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
            fail("cannot read dataset " + path);
        return out;
    }

    hid_t openObject(const std::string& path) const {
        if (!linkExists(path)) fail("no object " + path);
        const hid_t o = H5Oopen(file, path.c_str(), H5P_DEFAULT);
        if (o < 0) fail("cannot open " + path);
        return o;
    }
};

Hdf5File::Hdf5File(const std::filesystem::path& path, Mode mode)
    : m_impl(std::make_unique<Impl>()), m_path(path) {
    m_impl->name = path.string();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions, not stderr noise
    if (mode == Mode::Create) {
        m_impl->file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
        if (m_impl->file < 0)
            throw IoError(path.string(), "cannot create HDF5 file", "check that the folder is writable");
    } else {
        if (!std::filesystem::exists(path))
            throw IoError(path.string(), "file not found", "run the stage that writes it first");
        if (H5Fis_hdf5(path.c_str()) <= 0)
            throw IoError(path.string(), "not an HDF5 file (or truncated)", "re-run the stage that writes it");
        m_impl->file = H5Fopen(path.c_str(), mode == Mode::ReadOnly ? H5F_ACC_RDONLY : H5F_ACC_RDWR,
                               H5P_DEFAULT);
        if (m_impl->file < 0) throw IoError(path.string(), "cannot open HDF5 file");
    }
}

Hdf5File::~Hdf5File() {
    if (m_impl && m_impl->file >= 0) H5Fclose(m_impl->file);
}
Hdf5File::Hdf5File(Hdf5File&&) noexcept = default;
Hdf5File& Hdf5File::operator=(Hdf5File&&) noexcept = default;

void Hdf5File::createGroup(const std::string& path) { m_impl->ensureGroup(path); }
bool Hdf5File::exists(const std::string& path) const { return m_impl->linkExists(path); }

// Every dataset gets its units and a description (docs/contracts.yaml); the shape check is
// Impl::write's.
template <typename T>
void Hdf5File::writeDocumented(const std::string& p, const std::vector<T>& d, const std::string& units,
                               const std::string& description, std::vector<std::uint64_t> dims) {
    if (units.empty() || description.empty())
        throw IoError(path().string(), "dataset " + p + " has no units or no description",
                      "give both (units \"1\" for pure numbers); see docs/contracts.yaml");
    m_impl->write(p, d, std::move(dims));
    setAttribute(p, "units", units);
    setAttribute(p, "description", description);
}

void Hdf5File::write(const std::string& p, const std::vector<double>& d, const std::string& u, const std::string& desc,
                     std::vector<std::uint64_t> dims) { writeDocumented(p, d, u, desc, std::move(dims)); }
void Hdf5File::write(const std::string& p, const std::vector<float>& d, const std::string& u, const std::string& desc,
                     std::vector<std::uint64_t> dims) { writeDocumented(p, d, u, desc, std::move(dims)); }
void Hdf5File::write(const std::string& p, const std::vector<std::int32_t>& d, const std::string& u,
                     const std::string& desc, std::vector<std::uint64_t> dims) {
    writeDocumented(p, d, u, desc, std::move(dims));
}
void Hdf5File::write(const std::string& p, const std::vector<std::int64_t>& d, const std::string& u,
                     const std::string& desc, std::vector<std::uint64_t> dims) {
    writeDocumented(p, d, u, desc, std::move(dims));
}
void Hdf5File::write(const std::string& p, const std::vector<std::uint8_t>& d, const std::string& u,
                     const std::string& desc, std::vector<std::uint64_t> dims) {
    writeDocumented(p, d, u, desc, std::move(dims));
}

std::vector<double> Hdf5File::readDoubles(const std::string& p) const { return m_impl->read<double>(p); }
std::vector<float> Hdf5File::readFloats(const std::string& p) const { return m_impl->read<float>(p); }
std::vector<std::int32_t> Hdf5File::readInts(const std::string& p) const { return m_impl->read<std::int32_t>(p); }
std::vector<std::int64_t> Hdf5File::readInt64s(const std::string& p) const { return m_impl->read<std::int64_t>(p); }
std::vector<std::uint8_t> Hdf5File::readBytes(const std::string& p) const { return m_impl->read<std::uint8_t>(p); }

std::vector<std::uint64_t> Hdf5File::dims(const std::string& path) const {
    if (!m_impl->linkExists(path)) m_impl->fail("no dataset " + path);
    Handle ds(H5Dopen2(m_impl->file, path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!ds.ok()) m_impl->fail("cannot open dataset " + path);
    Handle space(H5Dget_space(ds.get()), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    std::vector<hsize_t> d(static_cast<std::size_t>(std::max(rank, 0)));
    H5Sget_simple_extent_dims(space.get(), d.data(), nullptr);
    return {d.begin(), d.end()};
}

std::vector<std::string> Hdf5File::children(const std::string& group) const {
    std::vector<std::string> names;
    if (!m_impl->linkExists(group)) return names;
    Handle g(H5Gopen2(m_impl->file, group.c_str(), H5P_DEFAULT), H5Gclose);
    if (!g.ok()) return names;
    H5G_info_t info;
    H5Gget_info(g.get(), &info);
    for (hsize_t i = 0; i < info.nlinks; ++i) {
        const ssize_t len = H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
        std::string name(static_cast<std::size_t>(len), '\0');
        H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size() + 1, H5P_DEFAULT);
        names.push_back(name);
    }
    return names;
}

std::vector<std::string> Hdf5File::datasetPaths() const {
    std::vector<std::string> out;
    const auto visit = [&](const auto& self, const std::string& group) -> void {
        for (const auto& name : children(group)) {
            const std::string path = (group == "/" ? "" : group) + "/" + name;
            const H5I_type_t type = [&] {
                Handle obj(m_impl->openObject(path), H5Oclose);
                return H5Iget_type(obj.get());
            }();
            if (type == H5I_GROUP)
                self(self, path);
            else if (type == H5I_DATASET)
                out.push_back(path);
        }
    };
    visit(visit, "/");
    return out;
}

std::string Hdf5File::dataType(const std::string& path) const {
    if (!m_impl->linkExists(path)) m_impl->fail("no dataset " + path);
    Handle ds(H5Dopen2(m_impl->file, path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!ds.ok()) m_impl->fail("cannot open dataset " + path);
    Handle type(H5Dget_type(ds.get()), H5Tclose);
    const std::size_t bits = 8 * H5Tget_size(type.get());
    switch (H5Tget_class(type.get())) {
    case H5T_FLOAT: return "float" + std::to_string(bits);
    case H5T_INTEGER: return (H5Tget_sign(type.get()) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(bits);
    default: return "other";
    }
}

std::vector<std::string> Hdf5File::attributeNames(const std::string& path) const {
    Handle obj(m_impl->openObject(path), H5Oclose);
    std::vector<std::string> names;
    const int n = H5Aget_num_attrs(obj.get());
    for (int i = 0; i < n; ++i) {
        const ssize_t len = H5Aget_name_by_idx(obj.get(), ".", H5_INDEX_NAME, H5_ITER_INC, static_cast<hsize_t>(i),
                                               nullptr, 0, H5P_DEFAULT);
        if (len < 0) m_impl->fail("cannot list the attributes of " + path);
        std::string name(static_cast<std::size_t>(len), '\0');
        H5Aget_name_by_idx(obj.get(), ".", H5_INDEX_NAME, H5_ITER_INC, static_cast<hsize_t>(i), name.data(),
                           name.size() + 1, H5P_DEFAULT);
        names.push_back(name);
    }
    return names;
}

namespace {
void deleteAttrIfAny(hid_t obj, const std::string& name) {
    if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
}
}  // namespace

void Hdf5File::setAttribute(const std::string& path, const std::string& name, const std::string& value) {
    Handle obj(m_impl->openObject(path), H5Oclose);
    deleteAttrIfAny(obj.get(), name);
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), std::max<std::size_t>(value.size(), 1));
    H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(H5Acreate2(obj.get(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!attr.ok() || H5Awrite(attr.get(), type.get(), value.empty() ? "" : value.c_str()) < 0)
        m_impl->fail("cannot write attribute " + name + " on " + path);
}

void Hdf5File::setAttribute(const std::string& path, const std::string& name, double value) {
    Handle obj(m_impl->openObject(path), H5Oclose);
    deleteAttrIfAny(obj.get(), name);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(H5Acreate2(obj.get(), name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!attr.ok() || H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0)
        m_impl->fail("cannot write attribute " + name + " on " + path);
}

void Hdf5File::setAttribute(const std::string& path, const std::string& name, std::int64_t value) {
    Handle obj(m_impl->openObject(path), H5Oclose);
    deleteAttrIfAny(obj.get(), name);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(H5Acreate2(obj.get(), name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!attr.ok() || H5Awrite(attr.get(), H5T_NATIVE_INT64, &value) < 0)
        m_impl->fail("cannot write attribute " + name + " on " + path);
}

bool Hdf5File::hasAttribute(const std::string& path, const std::string& name) const {
    if (!m_impl->linkExists(path)) return false;
    Handle obj(m_impl->openObject(path), H5Oclose);
    return H5Aexists(obj.get(), name.c_str()) > 0;
}

std::string Hdf5File::stringAttribute(const std::string& path, const std::string& name) const {
    Handle obj(m_impl->openObject(path), H5Oclose);
    if (H5Aexists(obj.get(), name.c_str()) <= 0) m_impl->fail("no attribute " + name + " on " + path);
    Handle attr(H5Aopen(obj.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
    Handle type(H5Aget_type(attr.get()), H5Tclose);
    if (H5Tget_class(type.get()) != H5T_STRING) m_impl->fail("attribute " + name + " is not a string");
    if (H5Tis_variable_str(type.get()) > 0) {
        char* s = nullptr;
        Handle mt(H5Tcopy(H5T_C_S1), H5Tclose);
        H5Tset_size(mt.get(), H5T_VARIABLE);
        H5Aread(attr.get(), mt.get(), &s);
        std::string out = s ? s : "";
        H5free_memory(s);
        return out;
    }
    const std::size_t size = H5Tget_size(type.get());
    std::string out(size, '\0');
    H5Aread(attr.get(), type.get(), out.data());
    while (!out.empty() && out.back() == '\0') out.pop_back();
    return out;
}

double Hdf5File::numberAttribute(const std::string& path, const std::string& name) const {
    Handle obj(m_impl->openObject(path), H5Oclose);
    if (H5Aexists(obj.get(), name.c_str()) <= 0) m_impl->fail("no attribute " + name + " on " + path);
    Handle attr(H5Aopen(obj.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
    double v = 0;
    if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v) < 0) m_impl->fail("attribute " + name + " is not a number");
    return v;
}

void Hdf5File::stampProvenance(const Provenance& p) {
    for (const auto& [k, v] : p.attributes()) setAttribute("/", k, v);
}

}  // namespace rockslide
