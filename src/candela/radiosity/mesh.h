// Radiosity meshing: the scene's surfaces cut into patches (the shooters and gatherers of light)
// and each patch into elements (the receivers whose radiosity is displayed) — the two-level
// "substructuring" of Cohen, Greenberg, Immel & Brock 1986. Every surface is treated as
// Lambertian: reflectance ρ = material kd, emission E = material ke. Patches and elements are
// planar convex polygons with 3 or 4 corners, counter-clockwise seen from the front (normal
// side); light leaves and arrives on the front only. An emitter whose material says
// emission_two_sided is meshed twice, once facing each way.
//
// Units: radiosity quantities here are exitant radiance (W·sr⁻¹·m⁻²), i.e. B/π in the classic
// notation. The radiosity equation B_i = E_i + ρ_i Σ_j F_ij B_j is linear, so dividing it by π
// changes nothing, and ke keeps the meaning it has for the ray tracers (emitted radiance).
#pragma once

#include <cstdint>
#include <vector>

#include "candela/core/math.h"
#include "candela/scene/scene.h"

namespace candela::radiosity {

// A planar convex polygon of 3 or 4 corners.
struct Polygon {
    Vec3f p[4];
    int n = 0;  // 3 or 4
};

float area(const Polygon& poly);
Vec3f normal(const Polygon& poly);    // unit, by Newell's method
Vec3f centroid(const Polygon& poly);  // area centroid
// The point at (s, t) ∈ [0,1]²: bilinear for quads; for triangles the square is folded onto the
// triangle (s, t) → (1 − √s, √s(1 − t), √s·t), which is uniform in area.
Vec3f point_at(const Polygon& poly, float s, float t);
// Splits into 4 polygons of the same kind (edge midpoints; quads also the centre).
void split4(const Polygon& poly, Polygon out[4]);
// Cuts into pieces no longer than `size` along each side: quads into an nu × nv bilinear grid,
// triangles into n² similar triangles (n = ⌈longest edge / size⌉).
std::vector<Polygon> subdivide(const Polygon& poly, float size);
// Exactly n² cells: an n × n bilinear grid (quads) or n² similar triangles (triangles).
std::vector<Polygon> cells(const Polygon& poly, int n);

struct Element {
    Polygon poly;
    Vec3f normal, centroid;
    float area = 0;
    int patch = -1;
    bool buried = false;  // inside a solid (buried.h): left out of the display's vertex averages
};

struct Patch {
    Polygon poly;
    Vec3f normal, centroid;
    float area = 0;
    Vec3f emission;     // radiance
    Vec3f reflectance;  // ρ in [0,1) per channel
    int shape = -1;     // the scene::Shape it came from (-1 = added directly)
    int first_element = 0, element_count = 0;
};

struct Mesh {
    std::vector<Patch> patches;
    std::vector<Element> elements;  // grouped by patch: [first_element, + element_count)
    float scale = 1;                // scene diagonal (for epsilons)

    float total_area() const;
};

struct MeshOptions {
    float patch_size = 0;    // world units; 0 = scene diagonal / 10
    float element_size = 0;  // world units; 0 = patch size / 4
    // Adaptive subdivision after the solve (adaptive.h): rounds of splitting elements whose
    // reflected luminance differs from a neighbour's by more than adaptive_threshold × the
    // scene's largest, down to elements min_element_size long (0 = no limit but the rounds).
    int adaptive_levels = 0;  // 0 = off
    float adaptive_threshold = 0.1f;
    float min_element_size = 0;
};

// Meshes every shape of the scene (scene::tessellate; triangle pairs that form planar convex
// quads are merged so walls become quads). Emitters are one patch per polygon. Reflectance is
// clamped to 0.999 so that a closed scene still converges. A polygon with exactly the corners,
// order and facing of one already meshed (a surface listed twice) is skipped: the first copy stays.
// Elements buried inside solids (the floor under a box) neither reflect nor shoot (buried.h).
Mesh build_mesh(const scene::Scene& scene, const MeshOptions& options = {});

// What build_mesh(scene, options) would make, counted without making it (the memory estimate,
// radiosity/memory.h): the same polygons, patches of positive area and, per patch, the elements
// subdivide() cuts it into (of which build_mesh drops those of zero area; the count is not less).
// The patches are those before isolate_buried_elements splits each patch that holds a buried
// element into one patch per element (buried.h), which it cannot know without casting rays.
struct MeshCounts {
    size_t patches = 0, elements = 0;
};
MeshCounts count_mesh(const scene::Scene& scene, const MeshOptions& options = {});

// Adds one input polygon as patches of `patch_size` cut into elements of `element_size`
// (0 = one patch / one element). Returns the index of the first new patch.
int add_surface(Mesh& mesh, const Polygon& poly, Vec3f emission, Vec3f reflectance,
                float patch_size = 0, float element_size = 0, int shape = -1);

// Recomputes scale from the patches (after add_surface calls).
void finish_mesh(Mesh& mesh);

}  // namespace candela::radiosity
