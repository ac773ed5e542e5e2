// View-independent display of a radiosity solution: element radiance (constant per element)
// turned into a continuous per-vertex field by nodal averaging — each vertex takes the area-
// weighted mean of the elements around it (Cohen & Greenberg 1985, §5) — and drawn by the
// rasterizer's Gouraud path (ShadeModel::kSmooth, no lighting) from any camera.
//
// Welding: element corners within 1e-5 of the scene size and with normals less than ~25° apart
// become one vertex, so creases (floor meets wall) keep separate values. T-vertices — a corner
// of a small element in the middle of a larger neighbour's edge, left by non-uniform or adaptive
// subdivision — are inserted into that neighbour's polygon before it is triangulated (Baum et
// al. 1991), so the displayed mesh has no cracks and no colour discontinuity across the edge. The
// polygon is fanned from a corner whose two edges carry no T-vertex, or, where there is none,
// from an added centre vertex (radiance: the mean of the corners').
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "candela/film/film.h"
#include "candela/radiosity/mesh.h"
#include "candela/scene/scene.h"

namespace candela::radiosity {

struct DisplayMesh {
    std::vector<Vec3f> positions;  // world space
    std::vector<Vec3f> radiance;   // per vertex, linear RGB radiance
    std::vector<uint32_t> indices; // 3 per triangle, counter-clockwise front faces
    int t_vertices = 0;            // T-vertices inserted
};

// elements[i] has constant radiance[i]; scale = the scene's size (for the welding tolerance).
DisplayMesh make_display_mesh(std::span<const Element> elements, std::span<const Vec3f> radiance,
                              float scale);

// Draws the mesh from the scene's camera onto the scene's background, Gouraud-interpolated
// radiance (HDR: colours are scaled into [0,1] for the rasterizer and back). Film::depth holds
// the eye-space distance as the raster renderers write it.
film::Film render_display(const DisplayMesh& mesh, const scene::Scene& scene, int width, int height,
                          int spp);
// The same from any camera, onto `background`.
film::Film render_display(const DisplayMesh& mesh, const scene::Camera& camera, Vec3f background,
                          int width, int height, int spp);

// The element mesh beside the shaded result (`candela render -m radiosity --aov wireframe`): an
// image twice as wide, the shaded display on the left and on the right the same with every
// element's edges drawn over it in `line` colour — only where the edge is visible (depth-tested
// against the display's own depth buffer, with a small bias so edges on a surface win).
film::Film render_display_wireframe(const DisplayMesh& mesh, std::span<const Element> elements,
                                    const scene::Camera& camera, Vec3f background, int width,
                                    int height, int spp, Vec3f line = Vec3f(0.0f));

}  // namespace candela::radiosity
