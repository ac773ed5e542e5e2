// Form factors F_ij: the fraction of the power leaving patch i (diffusely) that arrives at j,
//   F_ij = (1/A_i) ∫_Ai ∫_Aj V(x, y) cos θ_x cos θ_y / (π r²) dA_y dA_x       (Goral et al. 1984)
// with reciprocity A_i F_ij = A_j F_ji and, in a closed enclosure, Σ_j F_ij = 1. Angles are
// measured from each surface's front normal; a surface facing away contributes nothing.
//
// Three ways, selectable (FormFactorMethod):
//  * hemicube (Cohen & Greenberg 1985): at points of the shooting patch, the scene's elements
//    are drawn by Candela's own rasterizer onto the five faces of a unit hemicube as an item
//    buffer (element id in the flat colour); each pixel adds its delta form factor
//    ΔF = ΔA / (π (u² + v² + 1)²) (top face) or v ΔA / (π (u² + v² + 1)²) (side faces) to the
//    element it shows. Occlusion comes free from the depth buffer.
//  * ray cast point-to-area (Wallace, Elmquist & Haines 1989): at points x of the receiving
//    element, the source patch is cut into k cells, each sampled at a jittered point y; each adds
//    V(x,y) times the disc approximation cos θ_x cos θ_y ΔA / (π r² + ΔA) of its cell (area ΔA),
//    with V traced by accel/. Where the disc approximation is poor — x closer to the cell than
//    8 times its size, as near a shared edge (it underestimates by 1/(1 + ΔA/πr²)) — the
//    cell's exact point-to-polygon factor times V is used instead (Wallace et al. subdivide the
//    source adaptively for the same reason).
//  * analytic point-to-polygon (Lambert; Baum, Rushmeier & Winget 1989, eq. 4): the exact
//    F_{dA→A} = (1/2π) Σ_k γ_k n·(R_k × R_{k+1})/|R_k × R_{k+1}| of the source polygon clipped
//    to the receiver's hemisphere, for pairs that rays show to be unoccluded; partly occluded
//    pairs fall back to the ray-cast estimate.
// Each method evaluates a point-to-area factor at n × n stratified points of one side and
// averages them, which converges to the area-to-area F as n grows.
#pragma once

#include <memory>
#include <span>
#include <string>

#include "candela/radiosity/mesh.h"

namespace candela::accel {
class Intersector;
}

namespace candela::radiosity {

enum class FormFactorMethod { kHemicube, kRayCast, kAnalytic };

// "hemicube", "raycast", "analytic"; throws candela::Error naming them.
FormFactorMethod parse_form_factor_method(const std::string& name);
const char* method_name(FormFactorMethod method);

struct FormFactorOptions {
    FormFactorMethod method = FormFactorMethod::kHemicube;
    int hemicube_resolution = 128;  // pixels across the top face (even); sides are res × res/2
    int ray_samples = 16;           // ray cast: points on the source patch per receiver point
    int points = 1;                 // n: n × n points on the patch (hemicube) / element (others)
};

// The unoccluded point-to-polygon form factor F_{dA(x, n) → poly}, exact (no visibility).
float point_to_polygon(Vec3f x, Vec3f n, const Polygon& poly);

class Hemicube;

// Patch-to-element form factors F_{p→e} over a mesh (substructuring: patches shoot, elements
// receive; F_{e→p} = F_{p→e} A_p / A_e by reciprocity). Builds what the method needs once
// (the item-buffer triangles, a BVH over the patches); row() is thread-safe.
class FormFactors {
public:
    FormFactors(const Mesh& mesh, const FormFactorOptions& options);
    ~FormFactors();
    FormFactors(const FormFactors&) = delete;
    FormFactors& operator=(const FormFactors&) = delete;

    // out[e] = F_{p→e} for every element e (out.size() == mesh.elements.size()). Elements of p
    // itself get 0. Runs in parallel inside.
    void row(int p, std::span<float> out) const;
    // F_{dA(x, n) → patch p} with visibility, by the ray-cast (or, when unoccluded, analytic)
    // method. Thread-safe.
    float point_to_patch(Vec3f x, Vec3f n, int p) const;
    const FormFactorOptions& options() const { return options_; }
    const accel::Intersector& intersector() const { return *accel_; }

private:
    float ray_cast(Vec3f x, Vec3f n, int p, uint32_t seed) const;
    // Area-weighted receiver points of a polygon (centroids of options.points² cells).
    void points(const Polygon& poly, std::vector<std::pair<Vec3f, float>>* out) const;
    bool unoccluded(Vec3f x, Vec3f n, int p) const;

    const Mesh& mesh_;
    FormFactorOptions options_;
    std::unique_ptr<accel::Intersector> accel_;
    std::unique_ptr<Hemicube> hemicube_;
    std::vector<std::vector<Polygon>> cells_;  // ray cast: each patch's source cells
};

}  // namespace candela::radiosity
