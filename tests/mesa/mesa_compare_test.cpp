// Candela's rasterizer against Mesa's fixed-function pipeline (OSMesa), pixel by pixel: the same
// scene, drawn by raster::render_scene (Gouraud or flat) and by Mesa (GL_SMOOTH or GL_FLAT) with
// the same GL state, converted to 8 bits without encoding (film::to_linear8, what GL writes).
// A pixel matches when every channel is within 2/255; at least 99.5 % of pixels must match (the
// rest: silhouette pixels, where correct rasterizers may differ by their tie rule).
//
// Set CANDELA_MESA_DUMP=<dir> to write each case as <dir>/<case>_{candela,mesa,diff}.ppm.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <ostream>
#include <string>

#include "candela/film/film.h"
#include "candela/raster/renderer.h"
#include "candela/scene/tessellate.h"
#include "mesa/osmesa_render.h"

namespace candela::mesa {
namespace {

constexpr int kWidth = 128;
constexpr int kHeight = 96;
constexpr int kTolerance = 2;           // per channel, in 1/255
constexpr double kMinMatching = 0.995;  // fraction of pixels

// A unit sphere at the origin seen from +z, one white-ish diffuse + specular material, no lights.
scene::Scene base_scene() {
    scene::Scene s;
    s.camera.position = {0, 0.4f, 4};
    s.camera.look_at = {0, 0, 0};
    s.camera.fov_y_deg = 40;
    s.camera.z_near = 1;
    s.camera.z_far = 20;
    s.background = {0.1f, 0.12f, 0.15f};
    scene::Material m;
    m.ka = {0.2f, 0.2f, 0.2f};
    m.kd = {0.7f, 0.6f, 0.5f};
    m.ks = {0.4f, 0.4f, 0.4f};
    m.shininess = 24;
    s.materials.push_back(m);
    scene::Shape sphere;
    sphere.type = scene::ShapeType::kSphere;
    sphere.radius = 1;
    s.shapes.push_back(sphere);
    s.global_ambient = {0.1f, 0.1f, 0.1f};
    return s;
}

scene::Light point_light(Vec3f position) {
    scene::Light l;
    l.type = scene::LightType::kPoint;
    l.position = position;
    return l;
}

struct Case {
    std::string name;
    std::function<scene::Scene()> build;
    raster::Shading shading = raster::Shading::kGouraud;
};

// Names the case in gtest's messages instead of dumping its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::vector<Case> cases() {
    std::vector<Case> v;
    v.push_back({"point_light", [] {
                     scene::Scene s = base_scene();
                     s.lights.push_back(point_light({2, 2, 3}));
                     return s;
                 }});
    v.push_back({"directional", [] {
                     scene::Scene s = base_scene();
                     scene::Light l;
                     l.type = scene::LightType::kDirectional;
                     l.direction = normalize(Vec3f{-1, -0.5f, -0.7f});
                     l.diffuse = {0.9f, 0.85f, 0.8f};
                     s.lights.push_back(l);
                     return s;
                 }});
    v.push_back({"spot_cutoff_exponent", [] {
                     scene::Scene s = base_scene();
                     scene::Light l = point_light({0, 0, 3});
                     l.type = scene::LightType::kSpot;
                     l.spot_direction = normalize(Vec3f{0.1f, 0.05f, -1});
                     l.spot_cutoff_deg = 15;
                     l.spot_exponent = 8;
                     s.lights.push_back(l);
                     return s;
                 }});
    v.push_back({"attenuation", [] {
                     scene::Scene s = base_scene();
                     scene::Light l = point_light({1.5f, 1, 2});
                     l.diffuse = {2, 2, 2};
                     l.ambient = {0.2f, 0.1f, 0.1f};
                     l.kc = 0.5f;
                     l.kl = 0.3f;
                     l.kq = 0.2f;
                     s.lights.push_back(l);
                     return s;
                 }});
    v.push_back({"two_lights", [] {
                     scene::Scene s = base_scene();
                     scene::Light a = point_light({-2, 1, 2});
                     a.diffuse = {0.8f, 0.3f, 0.2f};
                     a.specular = {1, 0.5f, 0.5f};
                     scene::Light b;
                     b.type = scene::LightType::kDirectional;
                     b.direction = normalize(Vec3f{-1, 0.2f, -1});
                     b.diffuse = {0.2f, 0.4f, 0.9f};
                     b.specular = {0.3f, 0.3f, 1};
                     s.lights.push_back(a);
                     s.lights.push_back(b);
                     return s;
                 }});
    v.push_back({"global_ambient_emission", [] {
                     scene::Scene s = base_scene();
                     s.global_ambient = {0.3f, 0.25f, 0.2f};
                     s.materials[0].ka = {0.6f, 0.7f, 0.8f};
                     s.materials[0].ke = {0.1f, 0.0f, 0.15f};
                     s.lights.push_back(point_light({0, 3, 3}));
                     return s;
                 }});
    v.push_back({"local_viewer_specular", [] {
                     scene::Scene s = base_scene();
                     s.settings.local_viewer = true;
                     s.materials[0].ks = {0.9f, 0.9f, 0.9f};
                     s.materials[0].shininess = 60;
                     s.lights.push_back(point_light({1, 1.5f, 2.5f}));
                     return s;
                 }});
    for (auto [name, mode] : {std::pair{"fog_linear", scene::Fog::Mode::kLinear},
                              std::pair{"fog_exp", scene::Fog::Mode::kExp},
                              std::pair{"fog_exp2", scene::Fog::Mode::kExp2}}) {
        v.push_back({name, [mode] {
                         scene::Scene s = base_scene();
                         s.lights.push_back(point_light({2, 2, 3}));
                         // A second sphere behind the first, so the fog varies across the image.
                         scene::Shape far = s.shapes[0];
                         far.center = {1.6f, 0.3f, -3};
                         s.shapes.push_back(far);
                         s.fog.mode = mode;
                         s.fog.color = {0.6f, 0.65f, 0.7f};
                         s.fog.start = 2.5f;
                         s.fog.end = 9;
                         s.fog.density = mode == scene::Fog::Mode::kExp ? 0.15f : 0.12f;
                         return s;
                     }});
    }
    v.push_back({"flat_low_poly",
                 [] {
                     scene::Scene s = base_scene();
                     // An explicit 12×8 sphere mesh, so both renderers draw the same facets.
                     s.meshes.push_back(scene::tessellate(s, s.shapes[0], {12, 8}));
                     s.shapes[0] = scene::Shape{};
                     s.shapes[0].type = scene::ShapeType::kMesh;
                     s.shapes[0].mesh = 0;
                     s.lights.push_back(point_light({2, 2, 3}));
                     return s;
                 },
                 raster::Shading::kFlat});
    return v;
}

void write_ppm(const std::string& path, int w, int h, const std::vector<uint8_t>& rgb) {
    if (FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fprintf(f, "P6\n%d %d\n255\n", w, h);
        std::fwrite(rgb.data(), 1, rgb.size(), f);
        std::fclose(f);
    }
}

class MesaCompare : public ::testing::TestWithParam<Case> {};

TEST_P(MesaCompare, MatchesMesaPixelByPixel) {
    const Case& c = GetParam();
    scene::Scene s = c.build();
    s.settings.width = kWidth;
    s.settings.height = kHeight;

    render::Settings options;
    options.width = kWidth;
    options.height = kHeight;
    film::Film film = raster::render_scene(s, c.shading, options);
    ASSERT_EQ(film.width, kWidth);
    ASSERT_EQ(film.height, kHeight);
    std::vector<uint8_t> ours = film::to_linear8(film);

    ShadeModel shade =
        c.shading == raster::Shading::kFlat ? ShadeModel::kFlat : ShadeModel::kSmooth;
    Image theirs = render(s, shade, kWidth, kHeight);

    // Guard against two blank images agreeing: the scene must cover a fair part of the frame.
    size_t n = size_t(kWidth) * kHeight, covered = 0;
    for (size_t i = 0; i < n; ++i)
        for (int ch = 0; ch < 3; ++ch)
            if (std::abs(int(theirs.rgba[i * 4 + ch]) -
                         int(std::nearbyint(s.background[ch] * 255))) > kTolerance) {
                ++covered;
                break;
            }
    EXPECT_GT(covered, n / 20) << c.name << ": Mesa drew almost nothing";

    size_t matching = 0, identical = 0;
    int worst = 0, worst_x = 0, worst_y = 0;
    std::vector<uint8_t> diff(n * 3);
    for (size_t i = 0; i < n; ++i) {
        int d = 0;
        for (int ch = 0; ch < 3; ++ch)
            d = std::max(d, std::abs(int(ours[i * 3 + ch]) - int(theirs.rgba[i * 4 + ch])));
        if (d <= kTolerance) ++matching;
        if (d == 0) ++identical;
        if (d > worst) worst = d, worst_x = int(i % kWidth), worst_y = int(i / kWidth);
        for (int ch = 0; ch < 3; ++ch) diff[i * 3 + ch] = uint8_t(std::min(255, d * 16));
    }
    double fraction = double(matching) / double(n);
    std::printf(
        "[ mesa     ] %-24s %7.3f %% within %d/255, %7.3f %% identical, largest difference %d at "
        "(%d, %d)\n",
        c.name.c_str(), 100 * fraction, kTolerance, 100 * double(identical) / double(n), worst,
        worst_x, worst_y);
    RecordProperty("matching_percent", std::to_string(100 * fraction));

    if (const char* dir = std::getenv("CANDELA_MESA_DUMP")) {
        std::vector<uint8_t> mesa_rgb(n * 3);
        for (size_t i = 0; i < n; ++i)
            for (int ch = 0; ch < 3; ++ch) mesa_rgb[i * 3 + ch] = theirs.rgba[i * 4 + ch];
        std::string base = std::string(dir) + "/" + c.name;
        write_ppm(base + "_candela.ppm", kWidth, kHeight, ours);
        write_ppm(base + "_mesa.ppm", kWidth, kHeight, mesa_rgb);
        write_ppm(base + "_diff.ppm", kWidth, kHeight, diff);
    }
    const uint8_t* m = theirs.at(worst_x, worst_y);
    const uint8_t* o = &ours[(size_t(worst_y) * kWidth + worst_x) * 3];
    EXPECT_GE(fraction, kMinMatching)
        << c.name << ": worst pixel (" << worst_x << ", " << worst_y << ") Candela (" << int(o[0])
        << ", " << int(o[1]) << ", " << int(o[2]) << ") vs Mesa (" << int(m[0]) << ", " << int(m[1])
        << ", " << int(m[2]) << "); rerun with CANDELA_MESA_DUMP=<dir> for images";
}

INSTANTIATE_TEST_SUITE_P(Scenes, MesaCompare, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                             return info.param.name;
                         });

}  // namespace
}  // namespace candela::mesa
