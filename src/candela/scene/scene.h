// The scene: plain data with integer handles (index into the owning vector, -1 = none), built by
// io/ loaders and read, never modified, by renderers. World space is right-handed, +y up.
// Colours are linear Rec.709 RGB. Angles are stored in degrees exactly as the user wrote them
// (converted where used), so `candela info` can echo them back.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "candela/core/math.h"

namespace candela::scene {

struct Camera {
    enum class Projection { kPerspective, kOrthographic };
    Projection projection = Projection::kPerspective;
    Vec3f position{0, 0, 5};
    Vec3f look_at{0, 0, 0};
    Vec3f up{0, 1, 0};
    float fov_y_deg = 45;     // perspective: full vertical field of view
    float ortho_height = 2;   // orthographic: full vertical extent of the view volume, world units
    float aspect = 0;         // width / height; 0 = from the image resolution
    float z_near = 0.1f;
    float z_far = 1000.0f;

    Mat4 eye_from_world() const { return candela::look_at(position, look_at, up); }
    Mat4 clip_from_eye(float image_aspect) const;
};

enum class LightType { kPoint, kDirectional, kSpot, kArea };
// "point", "directional", "spot", "area": the word the scene format uses for each
// (docs/scene-format.md), which `candela info`, the viewer's panel and the JSON writer show.
const char* light_type_name(LightType type);

// OpenGL light semantics (GL 2.1 §2.14.1). `diffuse` is the I of DESIGN.md's light units: a white
// Lambertian surface facing the light gets diffuse·cosθ·attenuation.
struct Light {
    LightType type = LightType::kPoint;
    Vec3f position{0, 0, 0};     // point, spot, area (centre of the quad)
    Vec3f direction{0, 0, -1};   // directional: the way the light travels (GL position = -direction)
    Vec3f ambient{0, 0, 0};
    Vec3f diffuse{1, 1, 1};
    Vec3f specular{1, 1, 1};
    float kc = 1, kl = 0, kq = 0;  // attenuation 1/(kc + kl·d + kq·d²); positional lights only
    Vec3f spot_direction{0, 0, -1};
    float spot_cutoff_deg = 180;   // [0, 90] or 180 (= no spot)
    float spot_exponent = 0;       // [0, 128]
    // Area lights: an emissive quad with corners position ± u/2 ± v/2, radiance `emission`,
    // emitted on the side of u × v (both sides if two_sided). The local methods and Whitted light
    // with a GL light at its centre with the user's diffuse/specular colours: a spot of cutoff 90°
    // and exponent 1 along u × v (a small Lambertian emitter's cosine lobe, front side only), or
    // a point light if two_sided. `shape` is the quad (or, for the stand-in of an emissive shape
    // of a bare model, that shape; io/load.h).
    Vec3f u{1, 0, 0}, v{0, 0, 1};
    Vec3f emission{0, 0, 0};
    bool two_sided = false;
    int shape = -1;
    bool stand_in = false;  // made by io::add_model_lights for an emissive shape (not the user's)
};

// How a texture lookup treats texcoords outside [0, 1] (GL 2.1 §3.8.7, glTF 2.0 samplers), per
// axis: s along u, t along v. kClamp (GL_CLAMP, the border colour) is the GL façade's only.
enum class TextureWrap { kRepeat, kClampToEdge, kClamp, kMirroredRepeat };
// GL 2.1 §3.8.8: the six minification filters; magnification takes kNearest or kLinear.
enum class TextureFilter {
    kNearest,
    kLinear,
    kNearestMipmapNearest,
    kLinearMipmapNearest,
    kNearestMipmapLinear,
    kLinearMipmapLinear,
};

// A texture's sampler state (glTF 2.0 §5.26 "Sampler", GL's texture parameters). The defaults
// are the scene renderers' (GL_REPEAT; trilinear minification, bilinear magnification). The ray
// tracers have no footprint to minify over: they sample the full-resolution image with the
// magnification filter (scene/texture_filter.h).
struct TextureSampler {
    TextureWrap wrap_s = TextureWrap::kRepeat, wrap_t = TextureWrap::kRepeat;
    TextureFilter min_filter = TextureFilter::kLinearMipmapLinear;
    TextureFilter mag_filter = TextureFilter::kLinear;
    bool operator==(const TextureSampler&) const = default;
};

// Linear RGB(A) texture, row 0 at the top of the image; texcoord (0,0) is the bottom-left corner
// as in OpenGL, so v is flipped on lookup.
struct Texture {
    std::string path;
    int width = 0, height = 0;
    std::vector<float> rgba;  // width·height·4, linear
    TextureSampler sampler;
};

// An affine map of texcoords applied before a texture lookup (glTF KHR_texture_transform), in
// Candela's texcoords (origin at the bottom-left): uv' = (a·u + b·v + c, d·u + e·v + f). Applied
// per vertex by the rasterizer (affine maps commute with the barycentric interpolation) and per
// hit by the ray tracers. The identity leaves texcoords untouched, bit for bit.
struct UvTransform {
    float a = 1, b = 0, c = 0;
    float d = 0, e = 1, f = 0;
    bool identity() const { return a == 1 && b == 0 && c == 0 && d == 0 && e == 1 && f == 0; }
    Vec2f apply(Vec2f uv) const {
        if (identity()) return uv;
        return {a * uv.x + b * uv.y + c, d * uv.x + e * uv.y + f};
    }
};

// A procedural checkerboard in texture space: `scale` squares per unit of u and of v, colour a on
// the square containing uv (0, 0)'s upper-right neighbourhood, alternating with b.
struct Checker {
    Vec3f a{1, 1, 1}, b{0, 0, 0};
    Vec2f scale{8, 8};
};

inline Vec3f checker_color(const Checker& c, Vec2f uv) {
    const long i = long(std::floor(uv.x * c.scale.x)) + long(std::floor(uv.y * c.scale.y));
    return (i & 1) ? c.b : c.a;
}

// One struct, two faces (DESIGN.md); this issue uses the classic OpenGL/MTL face.
// The BSDF the physical renderers use for a material (trace/bsdf/).
enum class BsdfModel {
    kAuto,               // from the classic coefficients: Lambert, normalized Phong, mirror, glass
    kLambert,            // kd/π
    kPhong,              // energy-conserving normalized Phong: kd/π + ks·(n+2)/(2π)·cosⁿα (R·V)
    kBlinnPhong,         // the same with N·H, exactly normalized: ks·(n+2)(n+4)/(8π(2^(−n/2)+n))·cosⁿθh
    kConductor,          // GGX rough conductor (complex IOR eta, k); smooth when roughness = 0
    kDielectric,         // GGX rough dielectric (ior); smooth when roughness = 0
    kMetallicRoughness,  // glTF 2.0 metallic-roughness (+ KHR_materials_transmission, ior)
    kMeasured,           // a MERL measured isotropic BRDF (Matusik et al. 2003)
};

// A measured BRDF table as its file holds it: MERL's three channels of 90·90·180 raw (unscaled)
// doubles, in file order (trace/bsdf/measured/merl.h reads it). Loaded by io/ (io/merl.h), as
// textures are, so that no renderer touches the file system.
struct MeasuredBrdf {
    std::string path;          // where it came from, for messages
    std::vector<double> raw;
};

struct Material {
    std::string name;
    Vec3f ka{0.2f, 0.2f, 0.2f};  // GL defaults
    Vec3f kd{0.8f, 0.8f, 0.8f};
    Vec3f ks{0, 0, 0};
    Vec3f ke{0, 0, 0};
    bool emission_two_sided = false;  // emit from the back face too (docs/scene-format.md)
    float shininess = 0;         // Phong exponent, [0, 128] as in OpenGL
    float alpha = 1;             // opacity (MTL d)
    Vec3f kr{0, 0, 0};           // mirror reflection
    Vec3f kt{0, 0, 0};           // transmission
    float ior = 1;
    int illum = 2;               // MTL illumination model, as read (io/obj.cpp maps it)
    // Whitted: weight kr and kt by the Fresnel reflectance of this surface even where
    // render.fresnel is off (MTL illum 5 and 7); kr then is the reflectance at normal incidence
    // of a surface that does not transmit (Schlick).
    bool fresnel = false;
    bool two_sided = false;      // light the back face with `back` (or this material) and -n
    int back = -1;               // material used for back faces under two-sided lighting
    // Back faces invisible (glTF doubleSided false): the rasterizer culls them and every ray
    // tracer's rays pass through them (accel::make_intersector's culling), shadow rays included.
    bool cull_back_faces = false;
    int diffuse_texture = -1;    // modulates kd (and ka, as GL_MODULATE does the lit colour)
    // A procedural checkerboard replacing the diffuse texture. The ray tracers evaluate it exactly;
    // the loader also bakes it into `diffuse_texture` so the rasterizer shows it too.
    bool has_checker = false;
    Checker checker;
    // Glossy reflection/refraction for distribution ray tracing (Cook 1984): the Phong exponent of
    // the lobe about the mirror/refraction direction; 0 = a perfect mirror / clear glass.
    float gloss = 0;

    // The physical face (DESIGN.md "Materials"), read by the path tracer. kAuto derives the model
    // from the classic coefficients above (docs/scene-format.md gives the rules); every other
    // model reads the fields below that it names.
    BsdfModel model = BsdfModel::kAuto;
    Vec3f base_color{0.8f, 0.8f, 0.8f};  // kMetallicRoughness: glTF baseColorFactor (linear)
    float metallic = 0;                  // kMetallicRoughness, [0, 1]
    float roughness = 0.5f;              // GGX: perceptual roughness, alpha = roughness²
    float anisotropy = 0;                // GGX: reserved, 0 = isotropic
    Vec3f eta{0.2f, 0.92f, 1.1f};        // kConductor: complex IOR eta + i·k per RGB (default copper)
    Vec3f k{3.9f, 2.45f, 2.14f};
    float transmission = 0;              // kMetallicRoughness: KHR_materials_transmission
    std::string measured;                // kMeasured: path of a MERL .binary file (resolved)
    int measured_brdf = -1;              // kMeasured: its table, into Scene::measured_brdfs
    int base_color_texture = -1;         // glTF: modulates base_color (diffuse_texture for kd)
    int metallic_roughness_texture = -1; // glTF: G = roughness, B = metallic (linear)
    int normal_texture = -1;             // tangent-space normal map (linear, [0,1] → [-1,1])
    float normal_scale = 1;
    int emissive_texture = -1;           // modulates ke
    int transmission_texture = -1;       // glTF: R modulates transmission (linear)
    // The texcoord transform of each texture reference above (glTF KHR_texture_transform).
    UvTransform diffuse_uv, base_color_uv, metallic_roughness_uv, normal_uv, emissive_uv,
        transmission_uv;
};

// Indexed triangle mesh in object space. normals/uvs are empty or one per position.
struct Mesh {
    std::string name;
    std::vector<Vec3f> positions;
    std::vector<Vec3f> normals;
    std::vector<Vec2f> uvs;
    std::vector<Vec2f> uvs1;        // a second UV set: light-map coordinates (glTF TEXCOORD_1)
    std::vector<Vec4f> tangents;    // optional: xyz tangent, w = ±1 bitangent sign (glTF TANGENT)
    std::vector<uint32_t> indices;  // 3 per triangle, counter-clockwise front faces
    size_t triangle_count() const { return indices.size() / 3; }
};

enum class ShapeType { kMesh, kSphere, kQuad, kBox, kQuadric, kDisk, kPolygon, kBezier };

// The quadric family, in object space with the axis along +y and the base at y = 0 (the ray
// tracers intersect them exactly; the rasterizer tessellates them):
//   cylinder    x² + z² = r²,                         0 ≤ y ≤ height, open at both ends
//   cone        x² + z² = (r·(1 − y/height))²,         apex at y = height, open base
//   paraboloid  y = height·(x² + z²)/r²,              a bowl, rim radius r at y = height
//   hyperboloid (x² + z²)/a² − (y − h/2)²/c² = 1,      one sheet, waist a at y = h/2, radius r
//                                                     at both ends
//   ellipsoid   x²/rx² + y²/ry² + z²/rz² = 1,          centred at the origin (no base)
enum class QuadricType { kCylinder, kCone, kParaboloid, kHyperboloid, kEllipsoid };

// An instance of a geometric primitive. Analytic shapes stay analytic (the ray tracers intersect
// them exactly); the rasterizer tessellates them (scene/tessellate.h).
struct Shape {
    ShapeType type = ShapeType::kMesh;
    Mat4 world_from_object;
    int material = 0;
    int mesh = -1;               // kMesh
    Vec3f center{0, 0, 0};       // kSphere, kQuad: object space
    float radius = 1;            // kSphere
    Vec3f u{2, 0, 0}, v{0, 0, -2};  // kQuad: edge vectors; corners center ± u/2 ± v/2, normal u×v
    Vec3f box_min{-1, -1, -1}, box_max{1, 1, 1};  // kBox
    QuadricType quadric = QuadricType::kCylinder;  // kQuadric
    float height = 1;            // kQuadric (not ellipsoid)
    float waist = 0.5f;          // kQuadric hyperboloid: the radius at mid-height, < radius
    Vec3f radii{1, 1, 1};        // kQuadric ellipsoid
    Vec3f normal{0, 1, 0};       // kDisk: object space, at `center`, of `radius`
    float inner_radius = 0;      // kDisk: an annulus when > 0
    // kPolygon: the vertices, object space, planar, counter-clockwise seen from the front;
    // kBezier: 16 control points per bicubic patch, row by row (P(u,v) = Σ B_c(u) B_r(v) cp[4r+c]).
    std::vector<Vec3f> points;
};

// The map from a quadric's own frame (axis +z, as accel/ intersects it) to the scene's object
// frame of ShapeType::kQuadric (axis +y, base at y = 0): a rotation of −90° about x, then for a
// hyperboloid (symmetric about its waist) a lift by height/2.
Mat4 quadric_frame(const Shape& shape);

struct Fog {
    enum class Mode { kNone, kLinear, kExp, kExp2 };
    Mode mode = Mode::kNone;
    Vec3f color{0, 0, 0};
    float density = 1, start = 0, end = 1;
};

enum class Highlight { kBlinnPhong, kPhong };  // N·H (OpenGL) or R·V (Phong 1975)
enum class FlatColorAt { kProvokingVertex, kCentroid };
enum class NormalMode { kFromFile, kFace, kAverage, kAreaWeighted, kAngleWeighted };

enum class Fresnel { kOff, kSchlick, kExact };

// Whitted ray tracing (trace/whitted.h) and its distribution extensions (Cook et al. 1984).
struct WhittedSettings {
    int max_depth = 5;              // levels of the ray tree below the primary ray
    float min_contribution = 1e-3f; // prune a branch whose weight falls below this (Hall 1983)
    bool shadows = true;            // shadow feelers; off: every light is visible everywhere
    bool transmissive_shadows = true;  // transparent occluders attenuate by kt instead of blocking
    Fresnel fresnel = Fresnel::kOff;   // off: constant kr, kt as Whitted 1980
    bool adaptive = false;          // Whitted's adaptive supersampling instead of stratified spp
    float adaptive_threshold = 0.1f;   // subdivide where corner samples differ by more than this
    int adaptive_depth = 2;         // at most 4^depth sub-squares per pixel
    int area_light_samples = 1;     // n: n×n stratified samples per area light; 1 = its centre
    bool glossy = true;             // distribute reflection/refraction over materials' gloss lobes
    float aperture = 0;             // thin-lens diameter, world units; 0 = pinhole
    float focus_distance = 0;       // along the view axis; 0 = the distance to camera.look_at
};

enum class SamplerKind { kIndependent, kSobol };  // PCG-hash, Owen-scrambled Sobol
enum class FilterKind { kBox, kGaussian, kMitchell };

struct PathSettings {
    int max_depth = 8;             // bounces; a path of depth d has d + 1 vertices after the eye
    int roulette_depth = 3;        // bounces before Russian roulette starts
    SamplerKind sampler = SamplerKind::kSobol;
    FilterKind filter = FilterKind::kBox;
    float filter_radius = 0.5f;    // pixels; box 0.5 = the pixel; gaussian 1.5, mitchell 2 typical
    float time_limit_s = 0;        // 0 = none; otherwise stop after the pass that crosses it
};

// Photon mapping (-m photon, docs/photon-mapping.md): Jensen's two-pass method.
struct PhotonSettings {
    int photons = 200000;          // photons emitted for the global map
    int caustic_photons = 200000;  // photons emitted for the caustic map (kept where light → specular+ → diffuse)
    int k = 50;                    // photons per density estimate (k nearest, cone filter)
    int gather_rays = 16;          // final-gathering rays per camera sample
    int max_depth = 8;             // bounces of a photon, and of a camera path through specular surfaces
};

// Stochastic progressive photon mapping (-m sppm, docs/photon-mapping.md; Hachisuka & Jensen
// 2009): each pass one camera pass and one photon pass; per-pixel radii shrink by α.
struct SppmSettings {
    int photons = 100000;      // photons emitted per pass
    float radius = 0;          // initial gather radius (scene units); 0 = 1/200 of the scene's diagonal
    float alpha = 2.0f / 3.0f; // the fraction of new photons kept: R² ← R²·(N + αM)/(N + M)
    int max_depth = 8;         // bounces of a photon, and specular bounces of a camera path
};

// Light arriving from infinitely far away along rays that escape the scene. With no map it is
// the constant `Scene::background`; with one, an equirectangular (lat-long) HDR image, +y up,
// u = 0.5 looking down -z, scaled by `intensity` and turned by `rotation_deg` about +y.
struct Environment {
    int texture = -1;              // into Scene::textures; -1 = constant background
    float intensity = 1;
    float rotation_deg = 0;
};

struct RenderSettings {
    std::string method = "phong";
    int width = 640, height = 480;
    int spp = 1;                  // samples per pixel (supersampling for the rasterizer)
    uint64_t seed = 0;
    Highlight highlight = Highlight::kBlinnPhong;
    bool local_viewer = false;
    bool two_sided_lighting = false;
    FlatColorAt flat_color_at = FlatColorAt::kProvokingVertex;
    NormalMode normals = NormalMode::kFromFile;  // kFromFile falls back to kAngleWeighted
    float crease_angle_deg = 60;   // adjacent faces meeting at more than this keep separate normals
    bool fog_per_vertex = false;   // GL evaluates fog per fragment (Mesa); per vertex on request
    bool cull_back_faces = false;
    bool textures_mipmapped = true;
    float exposure = 1;
    std::string tonemap = "clamp";
    WhittedSettings whitted;
    PathSettings path;
    PhotonSettings photon;
    SppmSettings sppm;
};

struct Scene {
    int version = 1;
    std::string source_path;     // the file it came from, for messages
    Camera camera;
    std::vector<Light> lights;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<MeasuredBrdf> measured_brdfs;  // tables loaded by io/ (io/merl.h)
    std::vector<Mesh> meshes;
    std::vector<Shape> shapes;
    Fog fog;
    Vec3f global_ambient{0.2f, 0.2f, 0.2f};  // GL_LIGHT_MODEL_AMBIENT default
    Vec3f background{0, 0, 0};
    Environment environment;
    RenderSettings settings;
    std::vector<std::string> approximations;  // what a foreign loader (pbrt, Mitsuba) mapped approximately, one line each; candela info lists them

    Bounds3f world_bounds() const;
};

// A camera that frames `bounds` from the +z side, slightly above, for scenes without one.
Camera frame_bounds(const Bounds3f& bounds, float fov_y_deg = 45);

}  // namespace candela::scene
