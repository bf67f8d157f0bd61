#include "render/ParaviewExport.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "pipeline/Errors.hpp"

namespace rockslide {

namespace {

std::filesystem::path tempFor(const std::filesystem::path& p) {
    std::string name = ".";
    name.append(p.filename().string()).append(".tmp").append(std::to_string(::getpid()));
    return p.parent_path() / name;
}

void commit(const std::filesystem::path& temp, const std::filesystem::path& target) {
    std::error_code ec;
    std::filesystem::rename(temp, target, ec);
    if (ec) {
        std::filesystem::remove(temp, ec);
        throw IoError(target.string(), "could not rename the finished file into place");
    }
}

void writePolyData(const std::filesystem::path& path, vtkPolyData* pd) {
    const auto temp = tempFor(path);
    vtkNew<vtkXMLPolyDataWriter> w;
    w->SetFileName(temp.string().c_str());
    w->SetInputData(pd);
    w->SetDataModeToAppended();
    w->EncodeAppendedDataOff();
    w->SetCompressorTypeToZLib();
    if (w->Write() != 1) {
        std::error_code ec;
        std::filesystem::remove(temp, ec);
        throw IoError(path.string(), "vtkXMLPolyDataWriter failed", "check the folder is writable");
    }
    commit(temp, path);
}

void writeText(const std::filesystem::path& path, const std::string& text) {
    const auto temp = tempFor(path);
    {
        std::ofstream out(temp, std::ios::binary);
        out << text;
        if (!out) throw IoError(path.string(), "could not write");
    }
    commit(temp, path);
}

std::string pvd(const std::vector<std::pair<double, std::string>>& entries) {
    std::ostringstream s;
    s.precision(10);
    s << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n"
         "  <Collection>\n";
    for (const auto& [t, f] : entries)
        s << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << f << "\"/>\n";
    s << "  </Collection>\n</VTKFile>\n";
    return s.str();
}

std::string numbered(const std::string& stem, std::size_t i) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s_%04zu.vtp", stem.c_str(), i);
    return buf;
}

}  // namespace

ParaviewFiles writeParaviewSeries(const std::filesystem::path& dir,
                                  const ParticleAttributes& attributes,
                                  const std::vector<ParticleFrame>& frames,
                                  const BondNetwork& bonds) {
    if (frames.empty()) throw Error("ParaView export: no snapshots");
    const std::size_t n = attributes.radius.size();
    if (attributes.part.size() != n)
        throw Error("ParaView export: " + std::to_string(n) + " radii but " +
                    std::to_string(attributes.part.size()) + " part ids");
    if (!bonds.pairs.empty() && bonds.breakTime.size() != bonds.pairs.size())
        throw Error("ParaView export: every bond needs a break time (NaN = intact)");
    for (const auto& p : bonds.pairs)
        if (p[0] < 0 || p[1] < 0 || std::size_t(p[0]) >= n || std::size_t(p[1]) >= n)
            throw Error("ParaView export: a bond refers to particle " +
                        std::to_string(std::max(p[0], p[1])) + " of " + std::to_string(n));
    std::filesystem::create_directories(dir);
    ParaviewFiles out;
    std::vector<std::pair<double, std::string>> series, bondSeries;
    for (std::size_t s = 0; s < frames.size(); ++s) {
        const auto& f = frames[s];
        if (f.position.size() != n || (!f.velocity.empty() && f.velocity.size() != n))
            throw Error("ParaView export: the snapshot at t = " + std::to_string(f.time) +
                        " s has " + std::to_string(f.position.size()) + " particles, expected " +
                        std::to_string(n));
        vtkNew<vtkPoints> pts;
        pts->SetDataTypeToDouble();
        pts->SetNumberOfPoints(static_cast<vtkIdType>(n));
        vtkNew<vtkCellArray> verts;
        vtkNew<vtkDoubleArray> radius, speed, velocity;
        vtkNew<vtkIntArray> part;
        radius->SetName("radius");
        speed->SetName("speed");
        velocity->SetName("velocity");
        velocity->SetNumberOfComponents(3);
        part->SetName("part");
        for (std::size_t i = 0; i < n; ++i) {
            const auto id = static_cast<vtkIdType>(i);
            pts->SetPoint(id, f.position[i].data());
            verts->InsertNextCell(1, &id);
            radius->InsertNextValue(attributes.radius[i]);
            part->InsertNextValue(attributes.part[i]);
            const Eigen::Vector3d v = f.velocity.empty() ? Eigen::Vector3d::Zero() : f.velocity[i];
            velocity->InsertNextTuple3(v.x(), v.y(), v.z());
            speed->InsertNextValue(v.norm());
        }
        vtkNew<vtkPolyData> pd;
        pd->SetPoints(pts);
        pd->SetVerts(verts);
        pd->GetPointData()->AddArray(radius);
        pd->GetPointData()->AddArray(part);
        pd->GetPointData()->AddArray(velocity);
        pd->GetPointData()->SetScalars(speed);
        const auto name = numbered("particles", s);
        writePolyData(dir / name, pd);
        out.files.push_back(dir / name);
        series.emplace_back(f.time, name);

        if (!bonds.pairs.empty()) {
            // Intact bonds at this time as lines between the particle centres.
            vtkNew<vtkCellArray> lines;
            for (std::size_t b = 0; b < bonds.pairs.size(); ++b) {
                const double tb = bonds.breakTime[b];
                if (std::isfinite(tb) && tb <= f.time) continue;
                const vtkIdType ids[2] = {bonds.pairs[b][0], bonds.pairs[b][1]};
                lines->InsertNextCell(2, ids);
            }
            vtkNew<vtkPolyData> bp;
            bp->SetPoints(pts);
            bp->SetLines(lines);
            const auto bname = numbered("bonds", s);
            writePolyData(dir / bname, bp);
            out.files.push_back(dir / bname);
            bondSeries.emplace_back(f.time, bname);
        }
    }
    out.particleSeries = dir / "run.pvd";
    writeText(out.particleSeries, pvd(series));
    out.files.push_back(out.particleSeries);
    if (!bondSeries.empty()) {
        out.bondSeries = dir / "bonds.pvd";
        writeText(out.bondSeries, pvd(bondSeries));
        out.files.push_back(out.bondSeries);
    }
    return out;
}

void writeTerrainVtp(const std::filesystem::path& path, const TriMesh& mesh) {
    if (mesh.vertices.empty() || mesh.triangles.empty())
        throw Error("ParaView export: the terrain mesh is empty");
    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToDouble();
    vtkNew<vtkDoubleArray> elevation;
    elevation->SetName("elevation");
    for (const auto& v : mesh.vertices) {
        pts->InsertNextPoint(v.x(), v.y(), v.z());
        elevation->InsertNextValue(v.z());
    }
    vtkNew<vtkCellArray> tris;
    vtkNew<vtkIntArray> ids;
    ids->SetName("surface_id");
    const auto nv = static_cast<std::int32_t>(mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
        const auto& t = mesh.triangles[i];
        for (int k = 0; k < 3; ++k)
            if (t[k] < 0 || t[k] >= nv)
                throw Error("ParaView export: a triangle refers to a missing vertex");
        const vtkIdType c[3] = {t[0], t[1], t[2]};
        tris->InsertNextCell(3, c);
        ids->InsertNextValue(i < mesh.surfaceIds.size() ? mesh.surfaceIds[i] : -1);
    }
    vtkNew<vtkPolyData> pd;
    pd->SetPoints(pts);
    pd->SetPolys(tris);
    pd->GetPointData()->SetScalars(elevation);
    pd->GetCellData()->AddArray(ids);
    if (!path.parent_path().empty()) std::filesystem::create_directories(path.parent_path());
    writePolyData(path, pd);
}

}  // namespace rockslide
