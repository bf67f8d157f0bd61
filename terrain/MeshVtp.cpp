#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "pipeline/Errors.hpp"
#include "terrain/AtomicOutput.hpp"
#include "terrain/MeshIo.hpp"

namespace rockslide {
namespace {
std::string xmlEscape(const std::string& s) {
    std::string o;
    for (char c : s) {
        switch (c) {
            case '&': o += "&amp;"; break;
            case '<': o += "&lt;"; break;
            case '>': o += "&gt;"; break;
            case '"': o += "&quot;"; break;
            case '-': o += "&#45;"; break;  // no "--" inside the comment
            default: o += c;
        }
    }
    return o;
}
}  // namespace

void writeMeshVtp(const TinResult& tin, const std::filesystem::path& path, const MeshFileInfo& info) {
    const auto& m = tin.mesh;
    std::ostringstream o;
    o << "<?xml version=\"1.0\"?>\n";
    o << "<!-- rockslide terrain mesh, LOCAL frame: x = easting - origin_x, y = northing - origin_y, z = elevation (m).\n";
    o << "     origin_x=" << fmt::format("{:.3f}", tin.originX) << " origin_y=" << fmt::format("{:.3f}", tin.originY)
      << " epsg=" << info.epsg << "\n";
    for (const auto& [k, v] : info.metadata) o << "     " << xmlEscape(k) << "=" << xmlEscape(v) << "\n";
    o << "-->\n";
    o << "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n";
    o << "<FieldData>\n<DataArray type=\"Float64\" Name=\"origin\" NumberOfTuples=\"1\" NumberOfComponents=\"2\" format=\"ascii\">"
      << fmt::format("{:.3f} {:.3f}", tin.originX, tin.originY) << "</DataArray>\n";
    o << "<DataArray type=\"Int32\" Name=\"epsg\" NumberOfTuples=\"1\" format=\"ascii\">" << info.epsg << "</DataArray>\n</FieldData>\n";
    o << "<Piece NumberOfPoints=\"" << m.vertices.size() << "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\""
      << m.triangles.size() << "\">\n";
    o << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const auto& v : m.vertices) o << fmt::format("{:.3f} {:.3f} {:.4f}\n", v.x(), v.y(), v.z());
    o << "</DataArray>\n</Points>\n<Polys>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
    for (const auto& t : m.triangles) o << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    o << "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < m.triangles.size(); ++k) o << 3 * (k + 1) << (k % 16 == 15 ? '\n' : ' ');
    o << "\n</DataArray>\n</Polys>\n<CellData Scalars=\"surface_id\">\n<DataArray type=\"Int32\" Name=\"surface_id\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < m.surfaceIds.size(); ++k) o << m.surfaceIds[k] << (k % 32 == 31 ? '\n' : ' ');
    o << "\n</DataArray>\n</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
    writeTextAtomic(path, o.str());
}

}  // namespace rockslide
