#include "candela/raster/renderer.h"

#include <gtest/gtest.h>

#include <cstring>

#include "candela/core/parallel.h"
#include "candela/shading/lighting.h"

namespace candela::raster {
namespace {

constexpr int kSize = 64;

// Camera at the origin looking down −z (eye space = world space), 90° field of view.
scene::Scene base_scene() {
    scene::Scene s;
    s.camera.position = {0, 0, 0};
    s.camera.look_at = {0, 0, -1};
    s.camera.up = {0, 1, 0};
    s.camera.fov_y_deg = 90;
    s.camera.z_near = 0.5f;
    s.camera.z_far = 100;
    s.settings.width = s.settings.height = kSize;
    s.background = {0.1f, 0.2f, 0.3f};
    scene::Light l;
    l.type = scene::LightType::kPoint;
    l.position = {1, 1.5f, -1};
    l.diffuse = {0.9f, 0.8f, 0.7f};
    l.specular = {1, 1, 1};
    l.ambient = {0.05f, 0.05f, 0.05f};
    s.lights.push_back(l);
    scene::Material m;
    m.kd = {0.7f, 0.5f, 0.3f};
    m.ks = {0.6f, 0.6f, 0.6f};
    m.shininess = 20;
    s.materials.push_back(m);
    return s;
}

void add_mesh(scene::Scene& s, std::vector<Vec3f> p, std::vector<Vec3f> n,
              std::vector<uint32_t> idx, int material = 0) {
    scene::Mesh m;
    m.positions = std::move(p);
    m.normals = std::move(n);
    m.indices = std::move(idx);
    s.meshes.push_back(m);
    scene::Shape sh;
    sh.type = scene::ShapeType::kMesh;
    sh.mesh = static_cast<int>(s.meshes.size()) - 1;
    sh.material = material;
    s.shapes.push_back(sh);
}

// The eye ray through the centre of film pixel (x, row), row 0 at the top.
Vec3f ray(int x, int row) {
    float gy = kSize - 1 - row + 0.5f;
    return {2 * (x + 0.5f) / kSize - 1, 2 * gy / kSize - 1, -1};
}

std::vector<shading::GLLight> gl_lights(const scene::Scene& s) {
    std::vector<shading::GLLight> out;
    for (const auto& l : s.lights)
        out.push_back(shading::to_gl_light(l, s.camera.eye_from_world()));
    return out;
}

shading::LightModel gl_model(const scene::Scene& s) {
    shading::LightModel m;
    m.global_ambient = s.global_ambient;
    m.local_viewer = s.settings.local_viewer;
    return m;
}

Vec3f lit(const scene::Scene& s, int material, Vec3f p, Vec3f n) {
    auto lights = gl_lights(s);
    return shading::clamp_color(shading::light_point(gl_model(s), lights,
                                                     shading::to_gl_material(s.materials[material]),
                                                     p, n))
        .xyz();
}

// Barycentric coordinates of p (on the plane of a, b, c).
Vec3f barycentric(Vec3f p, Vec3f a, Vec3f b, Vec3f c) {
    Vec3f n = cross(b - a, c - a);
    float inv = 1 / dot(n, n);
    return {dot(cross(c - b, p - b), n) * inv, dot(cross(a - c, p - c), n) * inv,
            dot(cross(b - a, p - a), n) * inv};
}

// A tilted triangle with three different normals.
struct Tri {
    Vec3f a{-2.5f, -2, -3}, b{2.5f, -1.5f, -4}, c{0.3f, 2.2f, -2.5f};
    Vec3f na = normalize(Vec3f{-0.3f, 0.1f, 1}), nb = normalize(Vec3f{0.4f, -0.2f, 1}),
          nc = normalize(Vec3f{0.1f, 0.5f, 1});
    // Ray-plane intersection: p = d·t with (p − a)·N = 0.
    bool hit(Vec3f d, Vec3f* p, Vec3f* bc) const {
        Vec3f N = cross(b - a, c - a);
        float t = dot(a, N) / dot(d, N);
        *p = d * t;
        *bc = barycentric(*p, a, b, c);
        return bc->x > 0.03f && bc->y > 0.03f && bc->z > 0.03f;
    }
};

TEST(RasterRenderer, GouraudBlendsClampedVertexColours) {
    scene::Scene s = base_scene();
    Tri t;
    add_mesh(s, {t.a, t.b, t.c}, {t.na, t.nb, t.nc}, {0, 1, 2});
    film::Film f = render_scene(s, Shading::kGouraud, {});
    Vec3f ca = lit(s, 0, t.a, t.na), cb = lit(s, 0, t.b, t.nb), cc = lit(s, 0, t.c, t.nc);
    int checked = 0;
    for (int row = 0; row < kSize; ++row) {
        for (int x = 0; x < kSize; ++x) {
            Vec3f p, bc;
            if (!t.hit(ray(x, row), &p, &bc)) continue;
            Vec3f e = ca * bc.x + cb * bc.y + cc * bc.z;
            Vec3f g = f.at(x, row);
            ASSERT_NEAR(g.x, e.x, 2e-4f) << x << "," << row;
            ASSERT_NEAR(g.y, e.y, 2e-4f) << x << "," << row;
            ASSERT_NEAR(g.z, e.z, 2e-4f) << x << "," << row;
            ++checked;
        }
    }
    EXPECT_GT(checked, 300);
    EXPECT_EQ(f.at(0, 0), s.background);
    EXPECT_TRUE(std::isinf(f.depth[0]));
}

TEST(RasterRenderer, PhongLightsEveryPixelAtTheAnalyticPoint) {
    scene::Scene s = base_scene();
    s.settings.local_viewer = true;
    // A plane z = −3 facing the camera, as two triangles; the light makes a highlight inside.
    Vec3f n{0, 0, 1};
    add_mesh(s, {{-4, -4, -3}, {4, -4, -3}, {4, 4, -3}, {-4, 4, -3}}, {n, n, n, n},
             {0, 1, 2, 0, 2, 3});
    film::Film phong = render_scene(s, Shading::kPhong, {});
    film::Film gouraud = render_scene(s, Shading::kGouraud, {});
    float max_diff = 0;
    for (int row = 0; row < kSize; ++row) {
        for (int x = 0; x < kSize; ++x) {
            Vec3f d = ray(x, row);
            Vec3f p = d * 3.0f;
            Vec3f e = lit(s, 0, p, n);
            Vec3f g = phong.at(x, row);
            ASSERT_NEAR(g.x, e.x, 5e-4f) << x << "," << row;
            ASSERT_NEAR(g.y, e.y, 5e-4f) << x << "," << row;
            ASSERT_NEAR(g.z, e.z, 5e-4f) << x << "," << row;
            ASSERT_NEAR(phong.depth[size_t(row) * kSize + x], 3.0f, 1e-3f);
            max_diff = std::max(max_diff, std::fabs(gouraud.at(x, row).x - g.x));
        }
    }
    EXPECT_GT(max_diff, 0.05f);  // the highlight is lost between Gouraud's four vertices
}

TEST(RasterRenderer, FlatUsesProvokingVertexOrCentroid) {
    scene::Scene s = base_scene();
    Tri t;
    add_mesh(s, {t.a, t.b, t.c}, {t.na, t.nb, t.nc}, {0, 1, 2});
    film::Film f = render_scene(s, Shading::kFlat, {});
    Vec3f last = lit(s, 0, t.c, t.nc);
    s.settings.flat_color_at = scene::FlatColorAt::kCentroid;
    film::Film fc = render_scene(s, Shading::kFlat, {});
    Vec3f centroid = lit(s, 0, (t.a + t.b + t.c) / 3.0f, normalize(t.na + t.nb + t.nc));
    ASSERT_GT(std::fabs(last.x - centroid.x), 1e-3f);
    int n = 0;
    for (int row = 0; row < kSize; ++row)
        for (int x = 0; x < kSize; ++x) {
            Vec3f p, bc;
            if (!t.hit(ray(x, row), &p, &bc)) continue;
            ++n;
            ASSERT_NEAR(f.at(x, row).x, last.x, 1e-6f);
            ASSERT_NEAR(f.at(x, row).z, last.z, 1e-6f);
            ASSERT_NEAR(fc.at(x, row).x, centroid.x, 1e-5f);
        }
    EXPECT_GT(n, 300);
}

TEST(RasterRenderer, TwoSidedBackMaterial) {
    scene::Scene s = base_scene();
    scene::Material back;
    back.kd = {0.1f, 0.9f, 0.2f};
    back.ks = {0, 0, 0};
    s.materials.push_back(back);
    s.materials[0].back = 1;
    // Wound clockwise as seen from the camera, normals pointing away: we see its back.
    Vec3f n{0, 0, -1};
    add_mesh(s, {{-4, -4, -3}, {-4, 4, -3}, {4, 4, -3}, {4, -4, -3}}, {n, n, n, n},
             {0, 1, 2, 0, 2, 3});
    for (Shading sh : {Shading::kGouraud, Shading::kPhong}) {
        s.settings.two_sided_lighting = true;
        film::Film two = render_scene(s, sh, {});
        s.settings.two_sided_lighting = false;
        film::Film one = render_scene(s, sh, {});
        for (int row = 8; row < kSize; row += 13) {
            for (int x = 8; x < kSize; x += 13) {
                Vec3f p = ray(x, row) * 3.0f;
                Vec3f eb = lit(s, 1, p, -n), ef = lit(s, 0, p, n);
                if (sh == Shading::kGouraud) {
                    // The blend of the back colours lit at the vertices of the triangle hit.
                    const auto& q = s.meshes[0].positions;
                    Vec3f bc = barycentric(p, q[0], q[1], q[2]);
                    int t2 = bc.x < 0 || bc.y < 0 || bc.z < 0;
                    uint32_t i1 = t2 ? 2 : 1, i2 = t2 ? 3 : 2;
                    bc = barycentric(p, q[0], q[i1], q[i2]);
                    eb = lit(s, 1, q[0], -n) * bc.x + lit(s, 1, q[i1], -n) * bc.y +
                         lit(s, 1, q[i2], -n) * bc.z;
                    ef = lit(s, 0, q[0], n) * bc.x + lit(s, 0, q[i1], n) * bc.y +
                         lit(s, 0, q[i2], n) * bc.z;
                }
                EXPECT_NEAR(two.at(x, row).y, eb.y, 5e-4f) << x << "," << row;
                EXPECT_NEAR(one.at(x, row).y, ef.y, 5e-4f) << x << "," << row;
            }
        }
        EXPECT_GT(two.at(32, 32).y, one.at(32, 32).y + 0.2f);
        s.settings.cull_back_faces = true;
        film::Film culled = render_scene(s, sh, {});
        EXPECT_EQ(culled.at(32, 32), s.background);
        s.settings.cull_back_faces = false;
    }
}

TEST(RasterRenderer, FogPerFragmentFromEyeDepth) {
    scene::Scene s = base_scene();
    s.materials[0] = scene::Material{};
    s.materials[0].ka = s.materials[0].kd = {0, 0, 0};
    s.materials[0].ke = {0.8f, 0.8f, 0.8f};  // a constant colour: all variation is fog
    s.fog.mode = scene::Fog::Mode::kExp;
    s.fog.density = 0.08f;
    s.fog.color = {0.2f, 0.4f, 0.6f};
    Vec3f n{0, 1, 0};
    // The floor reaches behind the eye (z = +10): the fog coordinate must still be right.
    add_mesh(s, {{-30, -1, 10}, {30, -1, 10}, {30, -1, -40}, {-30, -1, -40}}, {n, n, n, n},
             {0, 1, 2, 0, 2, 3});
    film::Film f = render_scene(s, Shading::kGouraud, {});
    s.settings.fog_per_vertex = true;
    film::Film pv = render_scene(s, Shading::kGouraud, {});
    float worst_pv = 0;
    int checked = 0;
    for (int row = 33; row < kSize; ++row) {
        Vec3f d = ray(32, row);
        Vec3f p = d * (-1 / d.y);
        if (p.z > -1 || p.z < -30) continue;
        float fog = std::exp(-0.08f * -p.z);
        float e = 0.8f * fog + 0.2f * (1 - fog);
        // Snapping the far vertices to 1/256 pixel moves them by ~0.1 in z: the tolerance.
        EXPECT_NEAR(f.at(32, row).x, e, 3e-4f) << row;
        EXPECT_NEAR(f.depth[size_t(row) * kSize + 32], -p.z, 2e-3f * -p.z);
        worst_pv = std::max(worst_pv, std::fabs(pv.at(32, row).x - e));
        ++checked;
    }
    EXPECT_GT(checked, 20);
    EXPECT_GT(worst_pv, 0.02f);  // per-vertex fog is visibly different on this long floor
}

TEST(RasterRenderer, TextureModulatesLitColour) {
    scene::Scene s = base_scene();
    scene::Texture tex;
    tex.width = tex.height = 2;
    tex.rgba = {0.5f, 0.25f, 1, 1, 0.5f, 0.25f, 1, 1, 0.5f, 0.25f, 1, 1, 0.5f, 0.25f, 1, 1};
    s.textures.push_back(tex);
    Vec3f n{0, 0, 1};
    add_mesh(s, {{-4, -4, -3}, {4, -4, -3}, {4, 4, -3}, {-4, 4, -3}}, {n, n, n, n},
             {0, 1, 2, 0, 2, 3});
    s.meshes[0].uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    film::Film plain = render_scene(s, Shading::kPhong, {});
    s.materials[0].diffuse_texture = 0;
    film::Film textured = render_scene(s, Shading::kPhong, {});
    Vec3f a = plain.at(20, 30), b = textured.at(20, 30);
    EXPECT_NEAR(b.x, a.x * 0.5f, 1e-5f);
    EXPECT_NEAR(b.y, a.y * 0.25f, 1e-5f);
    EXPECT_NEAR(b.z, a.z, 1e-5f);
}

// GL has one emission colour per material: an emissive texture (glTF) contributes its mean. A
// 2×2 emission map with one white texel of four gives a quarter of ke, with no light at all.
TEST(RasterRenderer, EmissiveTextureContributesItsMean) {
    scene::Scene s = base_scene();
    s.lights.clear();
    s.global_ambient = Vec3f(0);
    s.materials[0] = scene::Material{};
    s.materials[0].ke = {0.8f, 0.4f, 1};
    scene::Texture tex;
    tex.width = tex.height = 2;
    tex.rgba = {1, 1, 1, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    s.textures.push_back(tex);
    Vec3f n{0, 0, 1};
    add_mesh(s, {{-4, -4, -3}, {4, -4, -3}, {4, 4, -3}, {-4, 4, -3}}, {n, n, n, n},
             {0, 1, 2, 0, 2, 3});
    film::Film plain = render_scene(s, Shading::kPhong, {});
    EXPECT_NEAR(plain.at(20, 30).x, 0.8f, 1e-6f);
    s.materials[0].emissive_texture = 0;
    film::Film textured = render_scene(s, Shading::kPhong, {});
    Vec3f b = textured.at(20, 30);
    EXPECT_NEAR(b.x, 0.8f / 4, 1e-6f);
    EXPECT_NEAR(b.y, 0.4f / 4, 1e-6f);
    EXPECT_NEAR(b.z, 1.0f / 4, 1e-6f);
}

TEST(RasterRenderer, SphereBitIdenticalAcrossThreadsAndFactories) {
    scene::Scene s = base_scene();
    scene::Shape sphere;
    sphere.type = scene::ShapeType::kSphere;
    sphere.center = {0.2f, -0.1f, -3};
    sphere.radius = 1.2f;
    s.shapes.push_back(sphere);
    s.settings.width = 150;
    s.settings.height = 100;
    render::Settings o;
    o.spp = 4;
    set_thread_count(1);
    film::Film a = render_scene(s, Shading::kPhong, o);
    set_thread_count(2);
    film::Film b = make_raster_method(Shading::kPhong)->render(s, o);
    set_thread_count(0);
    ASSERT_EQ(a.rgb.size(), size_t(150 * 100));
    EXPECT_EQ(std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(Vec3f)), 0);
    // The sphere is there: the centre pixel is lit and nearer than the far plane.
    EXPECT_NE(a.at(78, 52), s.background);
    EXPECT_NEAR(a.depth[52 * 150 + 78], 3 - 1.2f, 0.05f);
    EXPECT_NE(make_raster_method(Shading::kFlat)->render(s, o).at(78, 52), a.at(78, 52));
    EXPECT_NE(make_raster_method(Shading::kGouraud), nullptr);
}

// A prepared scene drawn by one Rasterizer over and over (other methods, sizes and sample counts
// in between) gives render_scene's image and depth bit for bit, at 1 and 2 threads, and a frame
// of the size of the last one reuses the film's storage.
TEST(RasterRenderer, PreparedFramesMatchRenderScene) {
    scene::Scene s = base_scene();
    scene::Shape sphere;
    sphere.type = scene::ShapeType::kSphere;
    sphere.center = {0.2f, -0.1f, -3};
    sphere.radius = 1.2f;
    s.shapes.push_back(sphere);
    scene::Texture tex;
    tex.width = tex.height = 2;
    tex.rgba = {0.5f, 0.25f, 1, 1, 1, 1, 1, 1, 0.2f, 0.9f, 0.4f, 1, 0.5f, 0.25f, 1, 1};
    s.textures.push_back(tex);
    scene::Material m2 = s.materials[0];
    m2.diffuse_texture = 0;
    s.materials.push_back(m2);
    Vec3f n{0, 0, 1};
    add_mesh(s, {{-4, -4, -5}, {4, -4, -5}, {4, 4, -5}, {-4, 4, -5}}, {n, n, n, n},
             {0, 1, 2, 0, 2, 3}, 1);
    s.meshes.back().uvs = {{0, 0}, {3, 0}, {3, 3}, {0, 3}};
    s.fog.mode = scene::Fog::Mode::kLinear;
    s.fog.start = 2;
    s.fog.end = 8;
    s.fog.color = {0.5f, 0.5f, 0.6f};
    s.settings.flat_color_at = scene::FlatColorAt::kCentroid;

    PreparedScene prepared(s);
    Rasterizer rasterizer;
    film::Film film;
    struct Frame {
        Shading shading;
        int w, h, spp;
    };
    const Frame frames[] = {{Shading::kPhong, 150, 100, 1},  {Shading::kGouraud, 150, 100, 1},
                            {Shading::kFlat, 97, 61, 1},     {Shading::kPhong, 97, 61, 4},
                            {Shading::kGouraud, 150, 100, 1}, {Shading::kPhong, 150, 100, 1}};
    const Vec3f* storage = nullptr;
    for (int threads : {1, 2}) {
        set_thread_count(threads);
        for (const Frame& f : frames) {
            SCOPED_TRACE(testing::Message() << int(f.shading) << " " << f.w << "x" << f.h << " spp "
                                            << f.spp << " threads " << threads);
            render::Settings o;
            o.width = f.w;
            o.height = f.h;
            o.spp = f.spp;
            film::Film ref = render_scene(s, f.shading, o);
            rasterizer.render(prepared, s.camera, f.shading, f.w, f.h, f.spp, film);
            ASSERT_EQ(film.width, f.w);
            ASSERT_EQ(film.height, f.h);
            ASSERT_EQ(film.rgb.size(), ref.rgb.size());
            ASSERT_EQ(film.depth.size(), ref.depth.size());
            EXPECT_EQ(std::memcmp(film.rgb.data(), ref.rgb.data(), ref.rgb.size() * sizeof(Vec3f)),
                      0);
            EXPECT_EQ(
                std::memcmp(film.depth.data(), ref.depth.data(), ref.depth.size() * sizeof(float)),
                0);
            if (f.w == 150 && f.spp == 1) {
                if (storage) {
                    EXPECT_EQ(film.rgb.data(), storage);
                }
                storage = film.rgb.data();
            }
        }
    }
    set_thread_count(0);
    EXPECT_NE(film.at(78, 52), s.background);
}

}  // namespace
}  // namespace candela::raster
