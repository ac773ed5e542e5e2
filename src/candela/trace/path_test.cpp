// Path tracing against closed-form answers: the cosine-hemisphere sampler against its pdf
// (chi-square), pbrt's sphere with a point light at its centre, a white furnace, and thread
// independence (Pharr, Jakob & Humphreys, "Physically Based Rendering", 4th ed., §2.1 and §B.3
// for the test cases; Veach 1997 for the MIS the renderer uses).
#include "candela/trace/path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "candela/accel/geometry.h"
#include "candela/core/parallel.h"
#include "candela/io/load.h"
#include "candela/trace/bsdf/lambert.h"
#include "candela/trace/bsdf/sampling.h"
#include "candela/trace/sampler.h"
#include "candela/trace/whitted.h"
#include "support/test_random.h"
#include "support/film_mean.h"

namespace candela::trace {
namespace {

using testing::chi2_upper_tail;

TEST(PathSampling, CosineHemisphereChiSquare) {
    constexpr int kTheta = 16, kPhi = 32, kN = 200000;
    std::vector<double> observed(kTheta * kPhi, 0);
    for (int i = 0; i < kN; ++i) {
        const PixelSampler rng(42, 0, uint64_t(i));
        const Vec3f w = sample_cosine_hemisphere(rng.uniform2(0));
        ASSERT_GE(w.z, 0.0f);
        ASSERT_NEAR(length(w), 1.0f, 1e-4f);
        float phi = std::atan2(w.y, w.x);
        if (phi < 0) phi += 2 * kPi;
        const int a = std::min(kTheta - 1, int(w.z * kTheta));
        const int b = std::min(kPhi - 1, int(phi / (2 * kPi) * kPhi));
        observed[size_t(a) * kPhi + b] += 1;
    }
    // ∫ cosθ/π dω over the bin [c0, c1] × [φ0, φ1] = (c1² − c0²)/2 · (φ1 − φ0)/π.
    double chi2 = 0, total = 0;
    for (int a = 0; a < kTheta; ++a) {
        const double c0 = double(a) / kTheta, c1 = double(a + 1) / kTheta;
        const double p = (c1 * c1 - c0 * c0) / 2 * (2 * M_PI / kPhi) / M_PI;
        total += p * kPhi;
        for (int b = 0; b < kPhi; ++b) {
            const double e = p * kN, o = observed[size_t(a) * kPhi + b];
            ASSERT_GT(e, 5.0);
            chi2 += (o - e) * (o - e) / e;
        }
    }
    EXPECT_NEAR(total, 1.0, 1e-9);
    const double p_value = chi2_upper_tail(chi2, kTheta * kPhi - 1);
    EXPECT_GT(p_value, 0.01) << "chi2 = " << chi2;

    // The pdf integrates to 1 over the hemisphere and f·cosθ/pdf = kd for the Lambertian BSDF.
    const Lambert lambert{Vec3f(0.5f)};
    const Vec3f n = normalize(Vec3f{0.3f, -0.5f, 0.8f});
    for (int i = 0; i < 64; ++i) {
        const LambertSample s = lambert.sample(n, PixelSampler(7, 1, uint64_t(i)).uniform2(0));
        ASSERT_GT(s.pdf, 0);
        EXPECT_GT(dot(s.wi, n), 0);
        EXPECT_NEAR(s.f.x * dot(s.wi, n) / s.pdf, 0.5f, 1e-3f);
        EXPECT_NEAR(lambert.pdf(n, s.wi), s.pdf, 1e-3f);
    }
}

scene::Scene sphere_scene(float kd, Vec3f ke) {
    scene::Scene s;
    s.settings.width = 16;
    s.settings.height = 16;
    s.settings.method = "path";
    s.settings.path.max_depth = 64;  // truncation error 0.5^64
    s.global_ambient = Vec3f(0);
    s.camera.position = {0, 0, 0.2f};
    s.camera.look_at = {0, 0, -1};
    s.camera.fov_y_deg = 60;
    scene::Material m;
    m.name = "wall";
    m.kd = Vec3f(kd);
    m.ke = ke;
    // The camera is inside, on the sphere's back: an enclosure that emits inwards emits from
    // both faces (a sphere's front face is its outside).
    m.emission_two_sided = true;
    s.materials.push_back(m);
    scene::Shape sphere;
    sphere.type = scene::ShapeType::kSphere;
    sphere.center = {0, 0, 0};
    sphere.radius = 1;
    sphere.material = 0;
    s.shapes.push_back(sphere);
    return s;
}

Vec3f mean(const film::Film& f) { return testing::film_mean(f); }

// pbrt's analytic case: a point light of radiant intensity π·I at the centre of a sphere of radius
// r with albedo kd. The wall's radiosity B satisfies B = kd·(π·I/r² + B) (a closed sphere of
// uniform radiosity irradiates itself by B), so L = B/π = kd·I/(r²·(1 − kd)): 1 for kd = ½, I = 1.
TEST(PathTracer, PointLightInsideSphere) {
    scene::Scene s = sphere_scene(0.5f, Vec3f(0));
    scene::Light l;
    l.type = scene::LightType::kPoint;
    l.position = {0, 0, 0};
    l.diffuse = Vec3f(1);
    s.lights.push_back(l);
    render::Settings opt;
    opt.spp = 128;
    const film::Film f = make_path_method()->render(s, opt);
    const Vec3f m = mean(f);
    EXPECT_NEAR(m.x, 1.0f, 0.02f);
    EXPECT_NEAR(m.y, 1.0f, 0.02f);
    EXPECT_NEAR(m.z, 1.0f, 0.02f);
}

// An emissive texture modulates ke where a ray sees the surface (glTF emissive maps): a black
// quad with ke = 2 under a texture whose left half is 0.25 and right half 1 shows 0.5 and 2.
TEST(PathTracer, EmissiveTextureModulatesEmission) {
    scene::Scene s;
    s.camera.position = {0, 0, 3};
    s.camera.look_at = {0, 0, 0};
    s.camera.fov_y_deg = 30;
    scene::Texture t;
    t.width = 2;
    t.height = 1;
    t.rgba = {0.25f, 0.25f, 0.25f, 1, 1, 1, 1, 1};
    s.textures.push_back(t);
    scene::Material m;
    m.kd = Vec3f(0);
    m.ke = Vec3f(2);
    m.emissive_texture = 0;
    s.materials.push_back(m);
    scene::Shape q;
    q.type = scene::ShapeType::kQuad;
    q.u = {4, 0, 0};
    q.v = {0, 4, 0};
    s.shapes.push_back(q);
    s.settings.width = 16;
    s.settings.height = 16;
    render::Settings opt;
    opt.spp = 4;
    const film::Film f = make_path_method()->render(s, opt);
    // The view covers the quad's middle (u in about [0.4, 0.6]): left of centre the texture's
    // first texel dominates, right of it the second (bilinear between the two texel centres).
    const float left = f.at(2, 8).x, right = f.at(13, 8).x;
    EXPECT_GT(left, 0.5f - 1e-3f);
    EXPECT_LT(left, 1.25f);
    EXPECT_GT(right, 1.25f);
    EXPECT_LT(right, 2.0f + 1e-3f);
    EXPECT_NEAR(f.at(8, 2).x, f.at(8, 13).x, 0.02f);  // constant along v (up to pixel jitter in u)
}

// Emitters emit from their front face only: seen from inside (its back), a sphere that emits
// from its outside sends nothing in — neither to the camera nor, by light sampling, to the wall.
TEST(PathTracer, OneSidedEmitterSendsNothingFromItsBack) {
    scene::Scene s = sphere_scene(0.5f, Vec3f(0.25f, 0.5f, 1.0f));
    s.materials[0].emission_two_sided = false;
    render::Settings opt;
    opt.spp = 8;
    const film::Film f = make_path_method()->render(s, opt);
    EXPECT_EQ(mean(f), Vec3f(0));
}

// White furnace: inside a closed sphere of albedo ½ emitting E, L = E + ½·L, so L = 2E.
TEST(PathTracer, WhiteFurnace) {
    const scene::Scene s = sphere_scene(0.5f, Vec3f(0.25f, 0.5f, 1.0f));
    render::Settings opt;
    opt.spp = 128;
    const film::Film f = make_path_method()->render(s, opt);
    const Vec3f m = mean(f);
    EXPECT_NEAR(m.x, 0.5f, 0.005f);
    EXPECT_NEAR(m.y, 1.0f, 0.01f);
    EXPECT_NEAR(m.z, 2.0f, 0.02f);
}

scene::Scene floor_scene() {
    scene::Scene s;
    s.settings.width = 16;
    s.settings.height = 16;
    s.settings.path.max_depth = 1;  // direct light only: the floor's bounce escapes
    s.global_ambient = Vec3f(0);
    s.camera.position = {0, 3, 2};
    s.camera.look_at = {0, 0, 0};
    s.camera.fov_y_deg = 40;
    scene::Material m;
    m.name = "floor";
    m.ka = Vec3f(0);
    m.kd = Vec3f(0.7f);
    s.materials.push_back(m);
    scene::Shape q;  // 4 × 4 in y = 0, facing +y
    q.type = scene::ShapeType::kQuad;
    q.u = {4, 0, 0};
    q.v = {0, 0, -4};
    s.shapes.push_back(q);
    return s;
}

// DESIGN.md's light units: direct diffuse light from point, spot and directional lights is the
// local model's kd·I·cosθ·spot/d² (GL with kc = 1, kl = kq = 0), so the path tracer's direct term
// matches Whitted's pixel for pixel (same centre rays, no noise from delta lights).
TEST(PathTracer, DeltaLightsMatchTheLocalModel) {
    scene::Scene s = floor_scene();
    scene::Light point;
    point.position = {0.5f, 1, 0};
    point.diffuse = Vec3f(0.3f, 0.2f, 0.1f);
    point.specular = Vec3f(0);
    point.kq = 1;  // GL: 1/d²; the path tracer ignores these constants and uses d² anyway
    point.kc = 0;
    scene::Light spot = point;
    spot.type = scene::LightType::kSpot;
    spot.position = {-0.5f, 1.5f, 0};
    spot.diffuse = Vec3f(0.5f);
    spot.spot_direction = {0, -1, 0};
    spot.spot_cutoff_deg = 30;
    spot.spot_exponent = 4;
    scene::Light sun;
    sun.type = scene::LightType::kDirectional;
    sun.direction = normalize(Vec3f{1, -2, 0.5f});
    sun.diffuse = Vec3f(0.2f);
    sun.specular = Vec3f(0);
    s.lights = {point, spot, sun};
    // The independent sampler puts a lone sample at the pixel centre, as Whitted does (Sobol's
    // first sample is scrambled within the pixel).
    s.settings.path.sampler = scene::SamplerKind::kIndependent;
    render::Settings opt;
    opt.spp = 1;
    const film::Film p = make_path_method()->render(s, opt);
    const film::Film w = make_whitted_method()->render(s, opt);
    ASSERT_EQ(p.rgb.size(), w.rgb.size());
    int lit = 0, off = 0;
    for (size_t i = 0; i < p.rgb.size(); ++i) {
        ASSERT_LT(max_component(w.rgb[i]), 1.0f);  // below GL's clamp
        if (max_component(w.rgb[i]) > 0) ++lit;
        bool differs = false;
        for (int c = 0; c < 3; ++c)
            differs |= std::fabs(p.rgb[i][c] - w.rgb[i][c]) > 1e-3f + 1e-3f * w.rgb[i][c];
        off += differs;
    }
    EXPECT_EQ(lit, int(p.rgb.size()));
    EXPECT_LE(off, 2);  // at most a pixel on the spot's hard edge may round either way
}

// MIS (Veach 1997): the floor's direct light from an emitter is the same whether estimated by
// light sampling alone (NEE), by BSDF sampling alone, or by both under the power heuristic — for
// each kind of emitter NEE samples: a quad (by area), a sphere (by solid angle) and a triangle
// mesh (by area over its triangles). The quad is also named by a Light::kArea entry, which adds
// nothing: emitters are found from their materials.
TEST(PathTracer, EmitterEstimatorsAgree) {
    for (int kind = 0; kind < 3; ++kind) {
        scene::Scene s = floor_scene();
        scene::Material e;
        e.name = "emitter";
        e.ka = e.kd = Vec3f(0);
        e.ke = Vec3f(2);
        s.materials.push_back(e);
        scene::Shape q;  // 1 × 1 at y = 0.75, facing −y
        q.type = scene::ShapeType::kQuad;
        q.center = {0, 0.75f, 0};
        q.u = {1, 0, 0};
        q.v = {0, 0, 1};
        q.material = 1;
        if (kind == 1) {
            q.type = scene::ShapeType::kSphere;
            q.radius = 0.3f;
        } else if (kind == 2) {  // a tetrahedron
            scene::Mesh m;
            m.positions = {{-0.4f, 0.6f, -0.3f}, {0.4f, 0.6f, -0.3f}, {0, 0.6f, 0.4f}, {0, 1, 0}};
            m.indices = {0, 1, 2, 0, 3, 1, 1, 3, 2, 2, 3, 0};  // counter-clockwise outside
            s.meshes.push_back(m);
            q.type = scene::ShapeType::kMesh;
            q.mesh = 0;
        }
        s.shapes.push_back(q);
        if (kind == 0) {
            scene::Light l;
            l.type = scene::LightType::kArea;
            l.position = q.center;
            l.u = q.u;
            l.v = q.v;
            l.emission = e.ke;
            l.shape = 1;
            s.lights.push_back(l);
        }
        s.camera.position = {0, 0.4f, 2.5f};  // the emitter itself is out of view
        s.camera.look_at = {0, 0, 0};
        s.camera.fov_y_deg = 30;
        render::Settings opt;
        opt.spp = 1024;
        PathOptions po;
        po.strategy = PathStrategy::kBsdf;
        const Vec3f bsdf = mean(make_path_method(po)->render(s, opt));
        opt.spp = 64;
        po.strategy = PathStrategy::kLight;
        const Vec3f nee = mean(make_path_method(po)->render(s, opt));
        po.strategy = PathStrategy::kMis;
        const Vec3f mis = mean(make_path_method(po)->render(s, opt));
        EXPECT_GT(mis.x, 0.02f) << kind;
        EXPECT_NEAR(bsdf.x, mis.x, 0.02f * mis.x) << kind;
        EXPECT_NEAR(nee.x, mis.x, 0.02f * mis.x) << kind;
    }
}

// A convex Lambertian sphere of albedo ρ in a uniform environment of radiance L reflects ρ·L
// everywhere (it never sees itself): a constant background and a constant map (through the map's
// importance sampling) both converge to it. The sphere fills the view.
TEST(PathTracer, UniformEnvironmentAroundDiffuseSphere) {
    for (const bool map : {false, true}) {
        scene::Scene s = sphere_scene(0.6f, Vec3f(0));
        s.camera.position = {0, 0, 3};
        s.camera.look_at = {0, 0, 0};
        s.camera.fov_y_deg = 20;
        s.settings.path.max_depth = 8;
        if (map) {
            scene::Texture t;
            t.width = 16;
            t.height = 8;
            t.rgba.assign(size_t(t.width) * t.height * 4, 0.5f);
            s.textures.push_back(t);
            s.environment.texture = 0;
            s.environment.intensity = 3;  // L = 1.5
            s.environment.rotation_deg = 10;
        } else {
            s.background = Vec3f(1, 0.5f, 2);
        }
        render::Settings opt;
        opt.spp = 64;
        const Vec3f m = mean(make_path_method()->render(s, opt));
        const Vec3f want = map ? Vec3f(0.9f) : Vec3f(0.6f, 0.3f, 1.2f);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(m[c], want[c], 0.01f * want[c]) << map;
    }
}

// White furnaces through the physical BSDFs (trace/bsdf/): an object that absorbs nothing, in a
// uniform environment, is invisible. A smooth glass sphere (exact Fresnel; the 1/η² radiance
// scaling on entering cancels on leaving) and a conductor whose Fresnel reflectance is 1
// (k → ∞) must both return the background in every direction.
scene::Scene furnace_scene(const scene::Material& m, Vec3f background) {
    scene::Scene s;
    s.settings.width = 16;
    s.settings.height = 16;
    s.settings.whitted.max_depth = 64;
    s.background = background;
    s.camera.position = {0, 0, 3};
    s.camera.look_at = {0, 0, 0};
    s.camera.fov_y_deg = 40;  // the sphere fills most of the view
    s.materials.push_back(m);
    scene::Shape sphere;
    sphere.type = scene::ShapeType::kSphere;
    sphere.radius = 1;
    s.shapes.push_back(sphere);
    return s;
}

TEST(PathTracer, FurnaceThroughGlassAndPerfectConductor) {
    const Vec3f bg{0.25f, 0.5f, 1.0f};
    scene::Material glass;
    glass.model = scene::BsdfModel::kDielectric;
    glass.roughness = 0;
    glass.ior = 1.5f;
    scene::Material classic;  // kAuto: kt → smooth dielectric, kt the tint
    classic.kd = Vec3f(0);
    classic.kt = Vec3f(1);
    classic.ior = 1.33f;
    scene::Material mirror;
    mirror.model = scene::BsdfModel::kConductor;
    mirror.roughness = 0;
    mirror.eta = Vec3f(1);
    mirror.k = Vec3f(1e4f);
    render::Settings opt;
    opt.spp = 64;
    for (const scene::Material& m : {glass, classic, mirror}) {
        const film::Film f = make_path_method()->render(furnace_scene(m, bg), opt);
        const Vec3f a = mean(f);
        EXPECT_NEAR(a.x, bg.x, 0.01f * bg.x) << int(m.model);
        EXPECT_NEAR(a.y, bg.y, 0.01f * bg.y) << int(m.model);
        EXPECT_NEAR(a.z, bg.z, 0.01f * bg.z) << int(m.model);
        // The mirror is exact per pixel; the glass per pixel up to Russian roulette's noise.
        for (const Vec3f& c : f.rgb) {
            ASSERT_NEAR(c.z, bg.z, m.model == scene::BsdfModel::kConductor ? 1e-3f : 0.2f);
        }
    }
    // A rough conductor of F = 1 loses what single-scattering GGX leaves out (0.914 of the
    // background over this image at roughness 0.5, measured), never gains.
    mirror.roughness = 0.5f;
    const Vec3f a = mean(make_path_method()->render(furnace_scene(mirror, bg), opt));
    EXPECT_LE(a.z, bg.z * 1.005f);
    EXPECT_GT(a.z, bg.z * 0.85f);
}

// MIS with glossy and transmissive BSDFs: the light's contribution through next-event estimation
// + BSDF sampling (power heuristic) equals BSDF sampling alone, for a rough conductor floor seen
// from above and for a rough glass sheet lit from above and seen from below (NEE across the
// surface, refraction's Jacobian and 1/η² in both estimators).
TEST(PathTracer, AreaLightMisWithGlossyAndTransmissiveBsdfs) {
    for (const bool below : {false, true}) {
        scene::Scene s = floor_scene();
        scene::Material& floor = s.materials[0];
        floor.model = below ? scene::BsdfModel::kDielectric : scene::BsdfModel::kConductor;
        floor.roughness = 0.5f;
        floor.ior = 1.5f;
        scene::Material e;
        e.name = "emitter";
        e.ka = e.kd = Vec3f(0);
        e.ke = Vec3f(2);
        s.materials.push_back(e);
        scene::Shape q;  // 1 × 1 at y = 0.75, facing −y
        q.type = scene::ShapeType::kQuad;
        q.center = {0, 0.75f, 0};
        q.u = {1, 0, 0};
        q.v = {0, 0, 1};
        q.material = 1;
        s.shapes.push_back(q);
        s.camera.position = {0, below ? -1.5f : 0.4f, 2.5f};
        s.camera.look_at = {0, 0, 0};
        s.camera.fov_y_deg = 30;
        render::Settings opt;
        opt.spp = 1024;
        const film::Film bsdf_only = make_path_method()->render(s, opt);
        scene::Light l;
        l.type = scene::LightType::kArea;
        l.position = q.center;
        l.u = q.u;
        l.v = q.v;
        l.emission = e.ke;
        l.shape = 1;
        s.lights.push_back(l);
        opt.spp = 256;
        const film::Film mis = make_path_method()->render(s, opt);
        const Vec3f a = mean(bsdf_only), b = mean(mis);
        EXPECT_GT(b.x, 0.02f) << below;
        EXPECT_NEAR(a.x, b.x, 0.03f * b.x) << below;
    }
}

// The path tracer's image of s at 1 and at 2 threads is the same bit for bit, and lit.
void expect_same_at_one_and_two_threads(const scene::Scene& s, const render::Settings& opt) {
    set_thread_count(1);
    const film::Film a = make_path_method()->render(s, opt);
    set_thread_count(2);
    const film::Film b = make_path_method()->render(s, opt);
    set_thread_count(0);
    ASSERT_EQ(a.rgb.size(), b.rgb.size());
    float sum = 0;
    for (size_t i = 0; i < a.rgb.size(); ++i) {
        ASSERT_EQ(a.rgb[i], b.rgb[i]) << i;
        sum += max_component(a.rgb[i]);
    }
    EXPECT_GT(sum, 0);  // the box is lit
}

TEST(PathTracer, BitIdenticalAtOneAndTwoThreads) {
    scene::Scene s = io::load_scene(std::string(CANDELA_SOURCE_DIR) + "/scenes/cornell-box.json");
    render::Settings opt;
    opt.width = 24;
    opt.height = 20;
    opt.spp = 4;
    expect_same_at_one_and_two_threads(s, opt);
}

// Splatting normalises by the weight sum (pbrt's weighted average): inside a closed sphere that
// only emits (kd = 0) every sample is exactly ke, so every pixel — borders included, and with
// Mitchell's negative lobes — is ke whatever the filter and radius.
TEST(PathFilm, FiltersNormaliseByTheirWeights) {
    scene::Scene s = sphere_scene(0, Vec3f(0.25f, 0.5f, 1));
    s.materials[0].kd = Vec3f(0);
    for (const auto& [kind, radius] :
         std::vector<std::pair<scene::FilterKind, float>>{{scene::FilterKind::kBox, 0.5f},
                                                          {scene::FilterKind::kBox, 1.0f},
                                                          {scene::FilterKind::kGaussian, 1.5f},
                                                          {scene::FilterKind::kMitchell, 2.0f}}) {
        s.settings.path.filter = kind;
        s.settings.path.filter_radius = radius;
        render::Settings opt;
        opt.width = 19;  // not a multiple of the tile size
        opt.height = 17;
        opt.spp = 8;
        const film::Film f = make_path_method()->render(s, opt);
        for (size_t i = 0; i < f.rgb.size(); ++i)
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(f.rgb[i][c], s.materials[0].ke[c], 1e-5f * s.materials[0].ke[c])
                    << "filter " << int(kind) << " pixel " << i;
    }
}

// DESIGN.md's determinism with the Sobol sampler and filters wider than a pixel (the tiles'
// aprons): bit-identical images at 1 and 2 threads.
TEST(PathFilm, SobolGaussianBitIdenticalAtOneAndTwoThreads) {
    scene::Scene s = io::load_scene(std::string(CANDELA_SOURCE_DIR) + "/scenes/cornell-box.json");
    s.settings.path.sampler = scene::SamplerKind::kSobol;
    for (const auto& [kind, radius] : std::vector<std::pair<scene::FilterKind, float>>{
             {scene::FilterKind::kGaussian, 1.5f}, {scene::FilterKind::kMitchell, 2.0f}}) {
        s.settings.path.filter = kind;
        s.settings.path.filter_radius = radius;
        render::Settings opt;
        opt.width = 40;  // 3 × 2 tiles
        opt.height = 20;
        opt.spp = 4;
        SCOPED_TRACE(int(kind));
        expect_same_at_one_and_two_threads(s, opt);
    }
}

// Progressive rendering: a time limit stops after the pass that crosses it, here the first
// (1 spp of the 64 asked for), and that image is bit for bit the 1-spp image; the spp AOV says
// how many samples were taken. The passes are 1, 1, 2, 4, ...: 4 spp = three passes, equal to
// rendering 4 spp with a generous limit.
TEST(PathFilm, TimeLimitKeepsWholePasses) {
    scene::Scene s = io::load_scene(std::string(CANDELA_SOURCE_DIR) + "/scenes/cornell-box.json");
    s.settings.path.filter = scene::FilterKind::kGaussian;
    s.settings.path.filter_radius = 1.5f;
    render::Settings opt;
    opt.width = 24;
    opt.height = 20;
    opt.spp = 1;
    const film::Film one = make_path_method()->render(s, opt);
    s.settings.path.time_limit_s = 1e-9f;
    opt.spp = 64;
    const film::Film limited = make_path_method()->render(s, opt);
    ASSERT_EQ(limited.spp.size(), one.rgb.size());
    for (size_t i = 0; i < one.rgb.size(); ++i) {
        ASSERT_EQ(limited.spp[i], 1.0f);
        ASSERT_EQ(limited.rgb[i], one.rgb[i]) << i;
    }
    s.settings.path.time_limit_s = 1e6f;
    opt.spp = 4;
    const film::Film four = make_path_method()->render(s, opt);
    s.settings.path.time_limit_s = 0;
    const film::Film four_again = make_path_method()->render(s, opt);
    for (size_t i = 0; i < four.rgb.size(); ++i) {
        ASSERT_EQ(four.spp[i], 4.0f);
        ASSERT_EQ(four.rgb[i], four_again.rgb[i]);
    }
}

// The AOVs: depth, shading normal and albedo (kd) of the first hit along the pixel centre.
TEST(PathFilm, AovsOfTheFirstHit) {
    scene::Scene s = sphere_scene(0.6f, Vec3f(0));
    s.materials[0].kd = Vec3f(0.6f, 0.4f, 0.2f);
    s.camera.position = {0, 0, 3};
    s.camera.look_at = {0, 0, 0};
    s.camera.fov_y_deg = 20;
    s.background = Vec3f(1);
    render::Settings opt;
    opt.spp = 2;
    const film::Film f = make_path_method()->render(s, opt);
    ASSERT_EQ(f.albedo.size(), f.rgb.size());
    for (size_t i = 0; i < f.rgb.size(); ++i) {
        EXPECT_EQ(f.albedo[i], s.materials[0].kd);
        EXPECT_EQ(f.spp[i], 2.0f);
        EXPECT_GT(f.depth[i], 2.0f - 1e-4f);  // the sphere's front is at z = 1, eye at z = 3
        EXPECT_LT(f.depth[i], 3.0f);
        // On the unit sphere the normal is the hit point, whose z is 3 − depth.
        EXPECT_NEAR(f.normal[i].z, 3 - f.depth[i], 1e-4f);
        EXPECT_NEAR(length(f.normal[i]), 1.0f, 1e-4f);
    }
}

}  // namespace
}  // namespace candela::trace

namespace candela::trace {
namespace {

// DiffuseRadiance (a surface point shaded as a path's first vertex) in direct light from delta
// lights: with max_depth 1 the bounce escapes into the black background, so the estimate is
// exactly ke + kd·I·cosθ/d² for the point light plus kd·I·cosθ for the sun (DESIGN.md "Light
// units": radiant intensity π·I against the BRDF kd/π) whatever the samples; with max_depth 0 a
// path of depth 0 sees the point's emission only.
TEST(PathDiffuseRadiance, DeltaLightsAreExactAndMaxDepthZeroIsEmission) {
    scene::Scene s = floor_scene();
    scene::Light point;
    point.position = {0.5f, 1, 0};
    point.diffuse = Vec3f(0.3f, 0.2f, 0.1f);
    scene::Light sun;
    sun.type = scene::LightType::kDirectional;
    sun.direction = normalize(Vec3f{1, -2, 0.5f});
    sun.diffuse = Vec3f(0.2f);
    s.lights = {point, sun};
    const auto accel = accel::make_intersector(accel::Kind::kBvh, accel::build_geometry(s));
    const Vec3f p{0.1f, 0, 0.2f}, n{0, 1, 0}, kd{0.7f, 0.5f, 0.3f}, ke{0.05f, 0, 0.01f};
    const Vec3f to = point.position - p;
    const float d2 = dot(to, to), cos_p = dot(n, to) / std::sqrt(d2),
                cos_s = dot(n, -sun.direction);
    const Vec3f want = ke + kd * (point.diffuse * (cos_p / d2) + sun.diffuse * cos_s);
    const DiffuseRadiance estimator(s, *accel);
    for (uint64_t key : {0u, 17u}) {
        const Vec3f got = estimator.estimate(p, n, kd, ke, 16, 1, key);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1e-5f) << c;
    }
    s.settings.path.max_depth = 0;
    EXPECT_EQ(diffuse_radiance(s, *accel, p, n, kd, ke, 16, 1, 0), ke);
}

// The white furnace at a single point: inside the closed sphere of albedo ½ emitting E, the
// outgoing radiance at any point of the wall is E/(1 − ½) = 2E. Keyed estimates repeat exactly.
TEST(PathDiffuseRadiance, WhiteFurnaceAtAPointOfTheWall) {
    const scene::Scene s = sphere_scene(0.5f, Vec3f(0.25f, 0.5f, 1.0f));
    const auto accel = accel::make_intersector(accel::Kind::kBvh, accel::build_geometry(s));
    const DiffuseRadiance estimator(s, *accel);
    const Vec3f p = normalize(Vec3f{0.3f, -0.9f, 0.2f}), n = -p;  // the inside faces the centre
    const Vec3f got = estimator.estimate(p, n, Vec3f(0.5f), Vec3f(0.25f, 0.5f, 1.0f), 4096, 3, 5);
    EXPECT_NEAR(got.x, 0.5f, 0.01f);
    EXPECT_NEAR(got.y, 1.0f, 0.02f);
    EXPECT_NEAR(got.z, 2.0f, 0.04f);
    EXPECT_EQ(estimator.estimate(p, n, Vec3f(0.5f), Vec3f(0.25f, 0.5f, 1.0f), 4096, 3, 5), got);
}

}  // namespace
}  // namespace candela::trace
