// Whitted ray tracing against closed-form answers: mirror, Snell offset through a slab, total
// internal reflection, shadows, nested media, agreement with the rasterizer, thread independence.
#include "candela/trace/whitted.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "candela/core/parallel.h"
#include "candela/io/load.h"
#include "candela/raster/renderer.h"
#include "candela/trace/camera.h"
#include "candela/trace/optics.h"
#include "candela/trace/sampler.h"

namespace candela::trace {
namespace {

scene::Material emitter(Vec3f ke, const char* name) {
    scene::Material m;
    m.name = name;
    m.ka = m.kd = m.ks = Vec3f(0);
    m.ke = ke;
    return m;
}

scene::Material glass(float ior) {
    scene::Material m;
    m.name = "glass";
    m.ka = m.kd = m.ks = Vec3f(0);
    m.kt = Vec3f(1);
    m.ior = ior;
    return m;
}

scene::Shape quad(Vec3f center, Vec3f u, Vec3f v, int material) {
    scene::Shape s;
    s.type = scene::ShapeType::kQuad;
    s.center = center;
    s.u = u;
    s.v = v;
    s.material = material;
    return s;
}

scene::Scene base_scene(int w, int h) {
    scene::Scene s;
    s.settings.width = w;
    s.settings.height = h;
    s.settings.method = "whitted";
    s.global_ambient = Vec3f(0);
    s.background = Vec3f(0);
    return s;
}

TEST(Optics, ReflectRefractFresnel) {
    const Vec3f d = normalize(Vec3f{1, -1, 0});
    const Vec3f n{0, 1, 0};
    // optics.h: wo = −d, pointing away from the surface.
    const Vec3f r = reflect(-d, n);
    EXPECT_NEAR(r.x, d.x, 1e-6f);
    EXPECT_NEAR(r.y, -d.y, 1e-6f);
    Vec3f t;
    ASSERT_TRUE(refract(-d, n, 1 / 1.5f, &t));
    // Snell: sin θt = sin θi / 1.5.
    EXPECT_NEAR(t.x, std::sin(radians(45)) / 1.5f, 1e-5f);
    EXPECT_LT(t.y, 0);
    // Leaving glass at 45° > the critical angle asin(1/1.5) = 41.8°: total internal reflection.
    EXPECT_FALSE(refract(-d, n, 1.5f, &t));
    EXPECT_TRUE(refract(-normalize(Vec3f{0.6f, -1, 0}), n, 1.5f, &t));  // 31° < 41.8°
    // Normal incidence: ((1 − 1.5)/(1 + 1.5))² = 0.04, both forms.
    EXPECT_NEAR(fresnel_exact(1, 1, 1.5f), 0.04f, 1e-6f);
    EXPECT_NEAR(fresnel_schlick(1, 1, 1.5f), 0.04f, 1e-6f);
    EXPECT_EQ(fresnel_exact(std::cos(radians(60)), 1.5f, 1), 1.0f);
    EXPECT_EQ(fresnel_schlick(std::cos(radians(60)), 1.5f, 1), 1.0f);
    EXPECT_NEAR(fresnel_exact(0, 1, 1.5f), 1.0f, 1e-5f);  // grazing
}

// The same bits, float for float.
bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// CameraRays::rays (AVX-512 lanes where the CPU has them) gives ray()'s very rays: the packet
// path of the Whitted renderer relies on it for byte-identical images.
TEST(CameraRays, PacketEqualsOneByOne) {
    scene::Camera cam;
    cam.position = {0, 1.6f, 6.5f};
    cam.look_at = {0.3f, 1.0f, 0};
    cam.fov_y_deg = 40;
    const CameraRays camera(cam, 1920, 1080);
    std::mt19937 gen(7);
    std::uniform_real_distribution<float> ux(0, 1920), uy(0, 1080);
    for (size_t n : {1, 5, 16}) {
        for (int round = 0; round < 200; ++round) {
            float x[16], y[16];
            for (size_t i = 0; i < n; ++i) x[i] = ux(gen), y[i] = uy(gen);
            if (round == 0) x[0] = 0, y[0] = 0, x[n - 1] = 1920, y[n - 1] = 1080;
            accel::Ray out[16];
            camera.rays(x, y, n, out);
            for (size_t i = 0; i < n; ++i) {
                const accel::Ray r = camera.ray(x[i], y[i]);
                for (int k = 0; k < 3; ++k) {
                    ASSERT_TRUE(same_bits(out[i].o[k], r.o[k])) << x[i] << " " << y[i] << " " << k;
                    ASSERT_TRUE(same_bits(out[i].d[k], r.d[k]))
                        << x[i] << " " << y[i] << " " << k << " " << out[i].d[k] << " " << r.d[k]
                        << " n " << n << " i " << i;
                }
                EXPECT_EQ(out[i].t_min, r.t_min);
                EXPECT_EQ(out[i].t_max, r.t_max);
            }
        }
    }
}

TEST(Optics, MediumStack) {
    MediumStack m;
    EXPECT_EQ(m.current(), 1.0f);
    m.push(3, 1.33f);
    m.push(5, 1.5f);
    EXPECT_EQ(m.current(), 1.5f);
    EXPECT_TRUE(m.remove(5));
    EXPECT_EQ(m.current(), 1.33f);
    EXPECT_FALSE(m.remove(7));
    EXPECT_TRUE(m.remove(3));
    EXPECT_EQ(m.current(), 1.0f);
}

TEST(Sampler, DependsOnlyOnItsKeys) {
    PixelSampler a(1, 2, 3), b(1, 2, 3), c(1, 2, 4), d(2, 2, 3);
    EXPECT_EQ(a.uniform(7), b.uniform(7));
    EXPECT_NE(a.uniform(7), c.uniform(7));
    EXPECT_NE(a.uniform(7), d.uniform(7));
    double sum = 0;
    for (int i = 0; i < 10000; ++i) {
        float u = PixelSampler(0, uint64_t(i), 0).uniform(0);
        ASSERT_GE(u, 0.0f);
        ASSERT_LT(u, 1.0f);
        sum += u;
    }
    EXPECT_NEAR(sum / 10000, 0.5, 0.02);
}

// A mirror at 45° sends the view ray along +x to a wall split in two colours at y = 0: the pixel
// above the centre sees the top colour times kr, the one below the bottom colour.
TEST(Whitted, MirrorReflectsTheExpectedColourAtTheExpectedPixel) {
    scene::Scene s = base_scene(65, 65);
    s.camera.position = {0, 0, 5};
    s.camera.fov_y_deg = 20;
    scene::Material mirror;
    mirror.name = "mirror";
    mirror.ka = mirror.kd = mirror.ks = Vec3f(0);
    mirror.kr = Vec3f(0.8f);
    s.materials = {mirror, emitter({1, 0, 0}, "red"), emitter({0, 0, 1}, "blue")};
    // Normal (1, 0, 1)/√2: u × v along it.
    s.shapes.push_back(quad({0, 0, 0}, Vec3f{1, 0, -1} * 3, {0, 3, 0}, 0));
    s.shapes.push_back(quad({3, 1, 0}, {0, 0, 6}, {0, 2, 0}, 1));   // top half, facing −x
    s.shapes.push_back(quad({3, -1, 0}, {0, 0, 6}, {0, 2, 0}, 2));  // bottom half
    film::Film f = make_whitted_method()->render(s, {});
    const Vec3f top = f.at(32, 20), bottom = f.at(32, 44);
    EXPECT_NEAR(top.x, 0.8f, 1e-5f);
    EXPECT_NEAR(top.z, 0.0f, 1e-5f);
    EXPECT_NEAR(bottom.z, 0.8f, 1e-5f);
    EXPECT_NEAR(bottom.x, 0.0f, 1e-5f);
}

// An orthographic view through a glass slab tilted by θ about y: a vertical edge behind it
// appears shifted by the Snell offset t·sin(θ − θr)/cos θr (θr = asin(sin θ / η)).
TEST(Whitted, GlassSlabShiftsAnEdgeByTheSnellOffset) {
    const int w = 200;
    const float width = 4, thickness = 1, eta = 1.5f, theta = radians(45);
    auto edge = [&](bool slab) {
        scene::Scene s = base_scene(w, 20);
        s.camera.projection = scene::Camera::Projection::kOrthographic;
        s.camera.ortho_height = width * 20 / w;
        s.camera.position = {0, 0, 10};
        s.camera.z_near = 0.1f;
        s.camera.z_far = 100;
        s.materials = {emitter(Vec3f(1), "white"), glass(eta)};
        // The backdrop: white for x > 0 at z = −5.
        s.shapes.push_back(quad({5, 0, -5}, {10, 0, 0}, {0, 10, 0}, 0));
        if (slab) {
            scene::Shape b;
            b.type = scene::ShapeType::kBox;
            b.box_min = {-20, -20, -thickness / 2};
            b.box_max = {20, 20, thickness / 2};
            b.world_from_object = rotate(theta, {0, 1, 0});
            b.material = 1;
            s.shapes.push_back(b);
        }
        film::Film f = make_whitted_method()->render(s, {});
        int first = -1;
        for (int x = 0; x < w; ++x)
            if (f.at(x, 10).x > 0.5f) {
                first = x;
                break;
            }
        return first;
    };
    const int without = edge(false), with = edge(true);
    const float theta_r = std::asin(std::sin(theta) / eta);
    const float offset = thickness * std::sin(theta - theta_r) / std::cos(theta_r);
    const float pixels = offset / (width / w);  // ≈ 16.5
    EXPECT_NEAR(float(with - without), pixels, 1.5f);
}

// Seen from inside glass, a surface tilted by α from the view ray: beyond the critical angle the
// ray reflects totally (to the green wall), below it refracts (to the red backdrop).
TEST(Whitted, TotalInternalReflectionBeyondTheCriticalAngle) {
    auto look = [&](float alpha_deg) {
        scene::Scene s = base_scene(9, 9);
        s.camera.projection = scene::Camera::Projection::kOrthographic;
        s.camera.ortho_height = 0.1f;
        s.camera.position = {0, 0, 0};
        s.camera.look_at = {0, 0, -1};
        s.camera.z_near = 0;
        s.camera.z_far = 100;
        s.materials = {glass(1.5f), emitter({0, 1, 0}, "green"), emitter({1, 0, 0}, "red")};
        const float a = radians(alpha_deg);
        // Geometric normal (sin α, 0, −cos α), pointing away from the camera: the camera is on
        // its back side, inside the glass.
        const Vec3f n{std::sin(a), 0, -std::cos(a)};
        const Vec3f v{0, 1, 0};
        const Vec3f u = cross(v, n);  // u × v = n
        s.shapes.push_back(quad({0, 0, -2}, u * 10, v * 10, 0));
        s.shapes.push_back(quad({-20, 0, 0}, {0, 0, 100}, {0, 100, 0}, 1));   // x = −20
        s.shapes.push_back(quad({0, 0, -30}, {100, 0, 0}, {0, 100, 0}, 2));   // z = −30
        return make_whitted_method()->render(s, {}).at(4, 4);
    };
    const Vec3f beyond = look(60);  // critical angle asin(1/1.5) = 41.8°
    EXPECT_NEAR(beyond.y, 1.0f, 1e-5f);
    EXPECT_NEAR(beyond.x, 0.0f, 1e-5f);
    const Vec3f below = look(20);
    EXPECT_NEAR(below.x, 1.0f, 1e-5f);
    EXPECT_NEAR(below.y, 0.0f, 1e-5f);
}

// A floor under a sphere lit from straight above: the point below the sphere gets ka·global
// ambient only; a point outside the shadow gets the diffuse term too.
TEST(Whitted, PointInShadowGetsOnlyTheAmbientTerm) {
    scene::Scene s = base_scene(41, 41);
    s.camera.position = {0, 6, 0.001f};
    s.camera.look_at = {0, 0, 0};
    s.camera.fov_y_deg = 60;
    s.global_ambient = Vec3f(0.3f);
    scene::Material floor;
    floor.name = "floor";
    floor.ka = {0.5f, 0.4f, 0.3f};
    floor.kd = Vec3f(0.8f);
    s.materials = {floor};
    s.shapes.push_back(quad({0, 0, 0}, {10, 0, 0}, {0, 0, -10}, 0));
    scene::Shape ball;
    ball.type = scene::ShapeType::kSphere;
    ball.center = {0, 2, 0};
    ball.radius = 0.5f;
    ball.material = 0;
    s.shapes.push_back(ball);
    scene::Light l;
    l.position = {0, 10, 0};
    s.lights.push_back(l);
    // Looking straight down from above the sphere would show the sphere; look past it.
    s.camera.position = {3, 6, 0};
    s.camera.look_at = {0, 0, 0};
    film::Film f = make_whitted_method()->render(s, {});
    film::Film lit = [&] {
        scene::Scene t = s;
        t.settings.whitted.shadows = false;
        return make_whitted_method()->render(t, {});
    }();
    // Find the floor point (0, 0, 0) in the image: project it.
    Mat4 clip = s.camera.clip_from_eye(1) * s.camera.eye_from_world();
    Vec3f ndc = transform_point(clip, {0, 0, 0});
    const int px = int((ndc.x + 1) * 0.5f * 41), py = int((1 - ndc.y) * 0.5f * 41);
    const Vec3f shadowed = f.at(px, py);
    EXPECT_NEAR(shadowed.x, 0.5f * 0.3f, 1e-5f);
    EXPECT_NEAR(shadowed.y, 0.4f * 0.3f, 1e-5f);
    EXPECT_NEAR(shadowed.z, 0.3f * 0.3f, 1e-5f);
    EXPECT_GT(lit.at(px, py).x, 0.5f);  // without shadows: lit
    EXPECT_GT(f.at(2, 38).x, 0.3f);     // a corner of the floor, outside the shadow
}

// Glass of η = 1.33 inside water of η = 1.33 bends nothing at its boundary when the medium stack
// is right (a wrong stack would refract by 1/1.33 again); the image equals water alone.
TEST(Whitted, NestedMediaUseTheIndexStack) {
    auto render = [](bool inner) {
        scene::Scene s = base_scene(48, 48);
        s.camera.position = {0, 0, 4};
        s.camera.fov_y_deg = 40;
        scene::Material m = emitter({1, 1, 1}, "white");
        scene::Material water = glass(1.33f);
        scene::Material glass_in_water = glass(1.33f);
        glass_in_water.name = "inner";
        s.materials = {m, water, glass_in_water};
        s.materials[0].has_checker = true;
        s.materials[0].checker.scale = {6, 6};
        s.materials[0].ke = Vec3f(0);
        s.materials[0].ka = Vec3f(1);
        s.global_ambient = Vec3f(1);
        s.shapes.push_back(quad({0, 0, -3}, {8, 0, 0}, {0, 8, 0}, 0));
        scene::Shape a;
        a.type = scene::ShapeType::kSphere;
        a.radius = 1;
        a.material = 1;
        s.shapes.push_back(a);
        if (inner) {
            scene::Shape b = a;
            b.radius = 0.6f;
            b.center = {0.2f, 0.1f, 0};
            b.material = 2;
            s.shapes.push_back(b);
        }
        return make_whitted_method()->render(s, {});
    };
    film::Film one = render(false), two = render(true);
    size_t same = 0;
    for (size_t i = 0; i < one.rgb.size(); ++i) same += std::fabs(one.rgb[i].x - two.rgb[i].x) < 1e-3f;
    EXPECT_GE(double(same) / double(one.rgb.size()), 0.995);
}

// With kr = kt = 0 and shadows off, Whitted is the local model at one ray per pixel: the same as
// the rasterizer's Phong shading of the same meshes (both interpolate vertex normals and call the
// same lighting code).
TEST(Whitted, WithoutShadowsAndSecondaryRaysMatchesRasterizedPhong) {
    for (const char* name : {"bunny.json", "shading.json", "cornell-box.json"}) {
        SCOPED_TRACE(name);
        scene::Scene s = io::load_scene(std::string(CANDELA_SOURCE_DIR) + "/scenes/" + name);
        s.settings.whitted.shadows = false;
        for (scene::Material& m : s.materials) m.kr = m.kt = Vec3f(0);
        render::Settings opt;
        opt.width = 160;
        opt.height = 120;
        opt.spp = 1;
        film::Film ray = make_whitted_method()->render(s, opt);
        film::Film ras = raster::render_scene(s, raster::Shading::kPhong, opt);
        EXPECT_GE(film::fraction_within(film::to_linear8(ray), film::to_linear8(ras), 1), 0.99);
    }
}

TEST(Whitted, BitIdenticalAtOneAndTwoThreads) {
    scene::Scene s = io::load_scene(std::string(CANDELA_SOURCE_DIR) + "/scenes/whitted.json");
    s.settings.whitted.area_light_samples = 2;
    s.settings.whitted.aperture = 0.05f;
    render::Settings opt;
    opt.width = 64;
    opt.height = 48;
    opt.spp = 4;
    set_thread_count(1);
    film::Film a = make_whitted_method()->render(s, opt);
    set_thread_count(2);
    film::Film b = make_whitted_method()->render(s, opt);
    s.settings.whitted.adaptive = true;
    film::Film c = make_whitted_method()->render(s, opt);
    set_thread_count(1);
    film::Film d = make_whitted_method()->render(s, opt);
    set_thread_count(0);
    ASSERT_EQ(a.rgb.size(), b.rgb.size());
    for (size_t i = 0; i < a.rgb.size(); ++i) {
        ASSERT_EQ(a.rgb[i], b.rgb[i]) << i;
        ASSERT_EQ(c.rgb[i], d.rgb[i]) << i;
    }
}

TEST(Whitted, DepthTreeAovAndTreeLimits) {
    scene::Scene s = io::load_scene(std::string(CANDELA_SOURCE_DIR) + "/scenes/whitted.json");
    render::Settings opt;
    opt.width = 64;
    opt.height = 48;
    opt.spp = 1;
    opt.aov = Aov::kDepthTree;
    film::Film f = make_whitted_method()->render(s, opt);
    float most = 0;
    for (const Vec3f& c : f.rgb) most = std::max(most, max_component(c));
    EXPECT_GT(most, 0.0f);
    // max_depth 0 is ray casting with shadows: no reflections, so no colour from the spheres'
    // kr/kt — rendering must still work and differ from the full tree.
    opt.aov = Aov::kNone;
    film::Film full = make_whitted_method()->render(s, opt);
    s.settings.whitted.max_depth = 0;
    film::Film flat = make_whitted_method()->render(s, opt);
    EXPECT_GT(film::rmse(full, flat), 0.0);
}

}  // namespace
}  // namespace candela::trace
