#pragma once
// The wall mesh the engine's tests slide, roll and throw spheres on: a rectangular grid of
// squares over vertex indices i = 0..nx, j = 0..ny, each square two triangles, counter-clockwise
// seen from above (normals up).
#include <functional>

#include "dem/Simulation.hpp"

namespace rockslide::testing {

// Vertex (i, j) at `vertex(i, j)`. Each square is split along its (i, j)-(i+1, j+1) diagonal, or
// with `alternate` along alternating diagonals (interior vertices of degree 4 and 8). Both
// triangles of square (i, j) get surface id `surface(i, j)` (0 without it).
inline dem::WallMesh gridMesh(int nx, int ny, const std::function<dem::Vec3(int, int)>& vertex, bool alternate = false,
                              const std::function<int(int, int)>& surface = {}) {
    dem::WallMesh m;
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) m.vertices.push_back(vertex(i, j));
    auto id = [&](int i, int j) { return j * (nx + 1) + i; };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            if (!alternate || (i + j) % 2 == 0) {
                m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
                m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
            } else {
                m.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
                m.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
            }
            const int s = surface ? surface(i, j) : 0;
            m.surfaceIds.push_back(s);
            m.surfaceIds.push_back(s);
        }
    return m;
}

}  // namespace rockslide::testing
