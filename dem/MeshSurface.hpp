#pragma once
// The terrain mesh read as a height field z = h(x, y): for a wall mesh made from a DEM (every
// vertical line meets it once), the elevation under a point and a sphere's vertical clearance.
// Used to check and repair initial states: a sphere whose centre starts below a two-sided wall
// is pushed out on the wrong side and falls through the terrain.
#include <cstdint>
#include <span>
#include <vector>

#include "dem/Simulation.hpp"

namespace rockslide::dem {

class MeshSurface {
public:
    explicit MeshSurface(const WallMesh& mesh);  // keeps a reference: the mesh must outlive it

    // Highest elevation of the mesh over (x, y) (m), NaN where no triangle covers the point.
    double heightAt(double x, double y) const;
    // Vertical clearance of a sphere: centre z - h(x, y) - radius (m; < 0: it cuts the surface,
    // < -radius: its centre is below it); NaN off the mesh.
    double clearance(const Vec3& centre, double radius) const;
    // Moves every sphere whose centre is below the surface straight up to clearance `gap`
    // (m, >= 0) and returns how many moved. Spheres off the mesh are left alone.
    std::size_t liftCentresAbove(std::span<Vec3> centres, std::span<const double> radii, double gap) const;

private:
    const WallMesh& m_mesh;
    double m_x0 = 0.0, m_y0 = 0.0, m_cell = 1.0;
    std::int64_t m_nx = 0, m_ny = 0;
    std::vector<std::int32_t> m_start, m_items;  // CSR: grid cell -> triangles over it
};

}  // namespace rockslide::dem
