// Light maps (lightmap.h, io/lightmap_files.h): charts that do not overlap and keep their gutter,
// texel samples on their surfaces, the furnace (B = E/(1 − ρ) in every texel), the Cornell box
// against the display's nodal field, dilation without background, the author's UVs (uvs1), and
// the files: glTF accessors inside the .bin, light-map UVs in [0,1], EXR/PNG equal to the map.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "candela/io/image.h"
#include "candela/io/lightmap_files.h"
#include "candela/io/load.h"
#include "candela/radiosity/lightmap.h"
#include "candela/radiosity/radiosity_renderer.h"
#include "support/test_radiosity.h"
#include "support/test_scenes.h"

namespace candela::radiosity {
namespace {

namespace fs = std::filesystem;

using testing::furnace_scene;

const BakeResult& bake_cornell() {
    static BakeResult cached = [] {
        scene::Scene scene = io::load_scene(CANDELA_SOURCE_DIR "/scenes/cornell-box.json");
        return bake(scene, testing::cornell_bake_options());
    }();
    return cached;
}

const scene::Scene& cornell_scene() {
    static scene::Scene s = io::load_scene(CANDELA_SOURCE_DIR "/scenes/cornell-box.json");
    return s;
}

const Lightmap& cornell_map() {
    static Lightmap map = [] {
        LightmapOptions o;
        o.size = 256;
        return bake_lightmap(cornell_scene(), bake_cornell().file.display, o);
    }();
    return map;
}

bool inside2(Vec2f p, Vec2f a, Vec2f b, Vec2f c) {
    auto side = [](Vec2f o, Vec2f d, Vec2f q) { return (d.x - o.x) * (q.y - o.y) - (d.y - o.y) * (q.x - o.x); };
    float s0 = side(a, b, p), s1 = side(b, c, p), s2 = side(c, a, p);
    return (s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0);
}

// Barycentrics of p projected onto triangle (a, b, c), 3D.
void bary3(Vec3f p, Vec3f a, Vec3f b, Vec3f c, float l[3]) {
    Vec3f n = cross(b - a, c - a);
    float inv = 1 / dot(n, n);
    l[0] = dot(cross(c - b, p - b), n) * inv;
    l[1] = dot(cross(a - c, p - c), n) * inv;
    l[2] = 1 - l[0] - l[1];
}

// The display mesh's Gouraud field at p by brute force over every triangle (not the hash grid).
bool display_at(const DisplayMesh& d, Vec3f p, Vec3f n, Vec3f* out) {
    // The closest triangle of the same orientation: planar within 1 cm, then least outside.
    float best = INFINITY;
    bool found = false;
    for (size_t t = 0; t + 2 < d.indices.size(); t += 3) {
        Vec3f a = d.positions[d.indices[t]], b = d.positions[d.indices[t + 1]],
              c = d.positions[d.indices[t + 2]];
        Vec3f fn = normalize(cross(b - a, c - a));
        if (dot(fn, n) < 0.9f || std::fabs(dot(p - a, fn)) > 1e-2f) continue;
        float l[3];
        bary3(p, a, b, c, l);
        float out_by = std::max(-std::min({l[0], l[1], l[2]}), 0.0f) + std::fabs(dot(p - a, fn));
        if (out_by >= best) continue;
        best = out_by;
        found = true;
        *out = d.radiance[d.indices[t]] * l[0] + d.radiance[d.indices[t + 1]] * l[1] +
               d.radiance[d.indices[t + 2]] * l[2];
    }
    return found;
}

TEST(Lightmap, ChartsDoNotOverlapAndKeepTheirGutter) {
    const Lightmap& map = cornell_map();
    const int W = map.width(), H = map.height(), g = map.gutter;
    ASSERT_GT(map.charts.size(), 10u);  // walls, the two blocks' faces, the light
    // Every chart corner inside [0,1]² with the gutter to the border.
    for (const Chart& c : map.charts)
        for (Vec2f uv : c.uvs) {
            ASSERT_GE(uv.x * W, g);
            ASSERT_LE(uv.x * W, W - g);
            ASSERT_GE(uv.y * H, g);
            ASSERT_LE(uv.y * H, H - g);
        }
    // Coverage by 4 × 4 sub-samples per texel (independent of the rasterizer's distance test):
    // no texel is touched by two charts, and touched texels of different charts are at least a
    // gutter apart.
    std::vector<int> owner(size_t(W) * H, -1);
    int touched = 0;
    for (size_t ci = 0; ci < map.charts.size(); ++ci) {
        const Chart& c = map.charts[ci];
        std::vector<char> mine(size_t(W) * H, 0);
        for (size_t t = 0; t < c.triangle_count(); ++t) {
            Vec2f p[3];
            for (int k = 0; k < 3; ++k) p[k] = {c.uvs[3 * t + k].x * W, c.uvs[3 * t + k].y * H};
            int x0 = int(std::floor(std::min({p[0].x, p[1].x, p[2].x})));
            int x1 = int(std::ceil(std::max({p[0].x, p[1].x, p[2].x})));
            int y0 = int(std::floor(std::min({p[0].y, p[1].y, p[2].y})));
            int y1 = int(std::ceil(std::max({p[0].y, p[1].y, p[2].y})));
            for (int y = std::max(y0, 0); y <= std::min(y1, H - 1); ++y)
                for (int x = std::max(x0, 0); x <= std::min(x1, W - 1); ++x)
                    for (int s = 0; s < 16 && !mine[size_t(y) * W + x]; ++s)
                        if (inside2({x + (s % 4 + 0.5f) / 4, y + (s / 4 + 0.5f) / 4}, p[0], p[1], p[2]))
                            mine[size_t(y) * W + x] = 1;
        }
        for (size_t i = 0; i < mine.size(); ++i) {
            if (!mine[i]) continue;
            ASSERT_EQ(owner[i], -1) << "texel " << i << " claimed by charts " << owner[i] << " and " << ci;
            owner[i] = int(ci);
            ++touched;
        }
    }
    EXPECT_GT(touched, W * H / 4) << "the packer should fill a fair part of the atlas";
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            int o = owner[size_t(y) * W + x];
            if (o < 0) continue;
            for (int dy = -(g - 1); dy <= g - 1; ++dy)
                for (int dx = -(g - 1); dx <= g - 1; ++dx) {
                    int nx = x + dx, ny = y + dy;
                    if (nx < 0 || ny < 0 || nx >= W || ny >= H) continue;
                    int p = owner[size_t(ny) * W + nx];
                    ASSERT_TRUE(p < 0 || p == o) << "charts " << o << " and " << p << " closer than the gutter";
                }
        }
    // The rasterizer's coverage contains every touched texel and claims nothing for another chart.
    for (size_t i = 0; i < owner.size(); ++i)
        if (owner[i] >= 0) {
            ASSERT_EQ(map.chart[i], owner[i]);
        }
}

TEST(Lightmap, TexelSamplesLieOnTheirTriangles) {
    const Lightmap& map = cornell_map();
    int checked = 0;
    for (size_t i = 0; i < map.chart.size(); ++i) {
        if (map.chart[i] < 0) continue;
        const Chart& c = map.charts[map.chart[i]];
        const int t = map.triangle[i];
        ASSERT_GE(t, 0);
        Vec3f a = c.positions[3 * t], b = c.positions[3 * t + 1], cc = c.positions[3 * t + 2];
        Vec3f n = normalize(cross(b - a, cc - a));
        Vec3f p = map.position[i];
        ASSERT_NEAR(dot(p - a, n), 0.0f, 1e-5f);
        float l[3];
        bary3(p, a, b, cc, l);
        for (float v : l) ASSERT_GT(v, 0.0f) << "strictly inside (nudged), so no sample leaks";
        ASSERT_GT(dot(map.normal[i], n), 0.9999f);
        ++checked;
    }
    EXPECT_EQ(checked, map.covered);
    EXPECT_EQ(map.unmatched, 0) << "every sample finds its display triangle";
}

TEST(Lightmap, FurnaceEveryTexelIsEOverOneMinusRho) {
    const float rho = 0.6f, e = 1.0f;
    scene::Scene scene = furnace_scene(rho, e);
    BakeOptions bo;
    bo.mesh.patch_size = 0.5f;
    bo.mesh.element_size = 0.25f;
    bo.solve.form_factors.method = FormFactorMethod::kAnalytic;
    bo.solve.form_factors.points = 2;
    bo.solve.threshold = 1e-5f;
    bo.solve.ambient = false;
    BakeResult r = bake(scene, bo);
    LightmapOptions o;
    o.size = 128;
    Lightmap map = bake_lightmap(scene, r.file.display, o);
    EXPECT_EQ(map.charts.size(), 6u);  // one per wall
    EXPECT_EQ(map.unmatched, 0);
    ASSERT_GT(map.covered, 6 * 100);
    const float expect = e / (1 - rho);
    for (size_t i = 0; i < map.chart.size(); ++i) {
        if (map.chart[i] < 0) continue;
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(map.image.rgb[i][k], expect, 0.01f * expect);
    }
}

TEST(Lightmap, CornellMatchesTheNodalFieldAtElements) {
    const BakeResult& r = bake_cornell();
    const Lightmap& map = cornell_map();
    std::vector<double> rel;
    for (const Element& el : r.file.elements) {
        // The element's centroid in the atlas: the chart triangle under it, its UVs interpolated.
        // (Planar within 1 cm: the box's walls are not quite flat; the nearest such triangle.)
        bool placed = false;
        float nearest = 1e-2f;
        Vec2f uv;
        for (const Chart& c : map.charts) {
            for (size_t t = 0; t < c.triangle_count(); ++t) {
                Vec3f a = c.positions[3 * t], b = c.positions[3 * t + 1], cc = c.positions[3 * t + 2];
                if (dot(c.normals[t], el.normal) < 0.99f) continue;
                float h = std::fabs(dot(el.centroid - a, c.normals[t]));
                if (h >= nearest) continue;
                float l[3];
                bary3(el.centroid, a, b, cc, l);
                if (std::min({l[0], l[1], l[2]}) < -1e-5f) continue;
                uv = c.uvs[3 * t] * l[0] + c.uvs[3 * t + 1] * l[1] + c.uvs[3 * t + 2] * l[2];
                placed = true;
                nearest = h;
            }
        }
        ASSERT_TRUE(placed) << "every element lies on a chart " << el.centroid.x << " " << el.centroid.y << " " << el.centroid.z << " n " << el.normal.x << " " << el.normal.y << " " << el.normal.z;
        Vec3f want;
        ASSERT_TRUE(display_at(r.file.display, el.centroid, el.normal, &want));
        Vec3f got = sample_bilinear(map.image, uv);
        double w = want.x + want.y + want.z, gsum = got.x + got.y + got.z;
        rel.push_back(std::fabs(gsum - w) / std::max(w, 1e-3));
    }
    ASSERT_GT(rel.size(), 100u);
    std::sort(rel.begin(), rel.end());
    // Bilinear texels reproduce the piecewise-linear field up to its kinks (display triangle
    // edges, about a texel wide at this density), so the median is tight and the tail looser.
    EXPECT_LT(rel[rel.size() / 2], 0.01) << "median relative difference";
    EXPECT_LT(rel[rel.size() * 95 / 100], 0.05) << "95th percentile";
}

TEST(Lightmap, DilationFillsTheGutterFromTheNearestChart) {
    const Lightmap& map = cornell_map();
    const int W = map.width(), H = map.height(), g = map.gutter;
    // Values per chart, as covered texels hold them.
    std::vector<std::set<std::tuple<float, float, float>>> values(map.charts.size());
    for (size_t i = 0; i < map.chart.size(); ++i)
        if (map.chart[i] >= 0) {
            Vec3f v = map.image.rgb[i];
            values[map.chart[i]].insert({v.x, v.y, v.z});
        }
    int filled = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const size_t i = size_t(y) * W + x;
            if (map.chart[i] >= 0) continue;
            // The nearest chart (Chebyshev distance) within the gutter, if unique by a margin.
            int best = INT32_MAX, second = INT32_MAX, who = -1;
            for (int dy = -g; dy <= g; ++dy)
                for (int dx = -g; dx <= g; ++dx) {
                    int nx = x + dx, ny = y + dy;
                    if (nx < 0 || ny < 0 || nx >= W || ny >= H) continue;
                    int c = map.chart[size_t(ny) * W + nx];
                    if (c < 0) continue;
                    int d = std::max(std::abs(dx), std::abs(dy));
                    if (c == who) best = std::min(best, d);
                    else if (d < best) second = std::min(second, best), best = d, who = c;
                    else second = std::min(second, d);
                }
            if (who < 0 || best > g / 2 || second <= best + 1) continue;
            Vec3f v = map.image.rgb[i];
            ASSERT_EQ(map.owner[i], who) << x << ", " << y;
            ASSERT_TRUE(values[who].count({v.x, v.y, v.z})) << "a value of its chart, not background";
            ++filled;
        }
    EXPECT_GT(filled, 1000);
    // Bilinear lookups half a texel outside a chart's edge texels read only that chart's values:
    // every texel 8-adjacent to a covered texel is owned by the same chart or covered.
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            int c = map.chart[size_t(y) * W + x];
            if (c < 0) continue;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    int nx = x + dx, ny = y + dy;
                    if (nx < 0 || ny < 0 || nx >= W || ny >= H) continue;
                    ASSERT_EQ(map.owner[size_t(ny) * W + nx], c);
                }
        }
}

TEST(Lightmap, AuthoredUvs1AreKeptUpToTheAtlasPlacement) {
    // A unit square on y = 0 (front up) whose light-map UVs use only the lower-left quarter
    // and are rotated: the chart must follow them (an affine image of uvs1), not a generated
    // projection.
    scene::Scene s;
    s.materials.push_back({});
    scene::Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 0, -1}, {0, 0, -1}};
    m.uvs1 = {{0.5f, 0}, {0.5f, 0.5f}, {0, 0.5f}, {0, 0}};
    m.indices = {0, 1, 2, 0, 2, 3};
    s.meshes.push_back(m);
    scene::Shape sh;
    sh.type = scene::ShapeType::kMesh;
    sh.mesh = 0;
    s.shapes.push_back(sh);
    std::vector<Chart> charts = make_charts(s);
    ASSERT_EQ(charts.size(), 1u);
    EXPECT_TRUE(charts[0].from_uvs1);
    int W, H;
    float d;
    LightmapOptions o;
    o.size = 64;
    pack_charts(charts, o, &W, &H, &d);
    // uv = offset + k · uvs1 for one k and offset: check with corners 0 and 2.
    const Chart& c = charts[0];
    ASSERT_EQ(c.uvs.size(), 6u);
    Vec2f k = {(c.uvs[2].x - c.uvs[0].x) / (0.0f - 0.5f), (c.uvs[2].y - c.uvs[0].y) / (0.5f - 0.0f)};
    EXPECT_NEAR(k.x, k.y, 1e-5f);
    for (int i = 0; i < 6; ++i) {
        Vec2f src = m.uvs1[m.indices[i]];
        EXPECT_NEAR(c.uvs[i].x, c.uvs[0].x + (src.x - 0.5f) * k.x, 1e-5f);
        EXPECT_NEAR(c.uvs[i].y, c.uvs[0].y + (src.y - 0.0f) * k.y, 1e-5f);
    }
}

TEST(Lightmap, FilesRoundTripAndTheGltfIsConsistent) {
    const Lightmap& map = cornell_map();
    fs::path dir = fs::temp_directory_path() / "candela_lightmap_test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    io::write_lightmap(dir.string(), map);
    // EXR: linear float32, equal to the map; PNG: the renderer's default encoding.
    scene::Texture exr = io::read_texture((dir / "lightmap.exr").string(), true);
    ASSERT_EQ(exr.width, map.width());
    ASSERT_EQ(exr.height, map.height());
    for (size_t i = 0; i < map.image.rgb.size(); ++i)
        for (int k = 0; k < 3; ++k) ASSERT_EQ(exr.rgba[4 * i + k], map.image.rgb[i][k]);
    int pw = 0, ph = 0;
    EXPECT_EQ(io::read_png8((dir / "lightmap.png").string(), &pw, &ph), film::to_srgb8(map.image));

    // glTF: valid JSON; buffer = the .bin; views and accessors inside it; UVs in [0,1].
    std::ifstream in(dir / "scene.gltf");
    nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["asset"]["version"], "2.0");
    std::ifstream bin_in(dir / "scene.bin", std::ios::binary);
    std::string bin((std::istreambuf_iterator<char>(bin_in)), std::istreambuf_iterator<char>());
    ASSERT_EQ(j["buffers"].size(), 1u);
    EXPECT_EQ(j["buffers"][0]["uri"], "scene.bin");
    ASSERT_EQ(j["buffers"][0]["byteLength"].get<size_t>(), bin.size());
    for (const auto& v : j["bufferViews"])
        ASSERT_LE(v["byteOffset"].get<size_t>() + v["byteLength"].get<size_t>(), bin.size());
    auto components = [](const std::string& type) { return type == "VEC3" ? 3 : type == "VEC2" ? 2 : 1; };
    for (const auto& a : j["accessors"]) {
        const auto& v = j["bufferViews"][a["bufferView"].get<size_t>()];
        size_t bytes = a["count"].get<size_t>() * components(a["type"]) * 4;  // float / uint32
        ASSERT_LE(a.value("byteOffset", size_t(0)) + bytes, v["byteLength"].get<size_t>());
    }
    const auto& mat = j["materials"][0];
    EXPECT_TRUE(mat["extensions"].contains("KHR_materials_unlit"));
    const size_t tex = mat["pbrMetallicRoughness"]["baseColorTexture"]["index"];
    EXPECT_EQ(j["images"][j["textures"][tex]["source"].get<size_t>()]["uri"], "lightmap.png");
    size_t triangles = 0, chart_triangles = 0;
    for (const Chart& c : map.charts) chart_triangles += c.triangle_count();
    const auto& prims = j["meshes"][0]["primitives"];
    for (size_t p = 0; p < prims.size(); ++p) {
        const auto& prim = prims[p];
        triangles += j["accessors"][prim["indices"].get<size_t>()]["count"].get<size_t>() / 3;
        const size_t uv_acc = prim["attributes"]["TEXCOORD_0"];
        EXPECT_EQ(prim["attributes"]["TEXCOORD_1"], uv_acc);
        const auto& a = j["accessors"][uv_acc];
        const auto& v = j["bufferViews"][a["bufferView"].get<size_t>()];
        const size_t n = a["count"];
        std::vector<float> uv(2 * n);
        std::memcpy(uv.data(), bin.data() + v["byteOffset"].get<size_t>(), uv.size() * 4);
        for (float t : uv) {
            ASSERT_GE(t, 0.0f);
            ASSERT_LE(t, 1.0f);
        }
        // And they are the chart's own UVs.
        ASSERT_EQ(n, map.charts[p].uvs.size());
        for (size_t i = 0; i < n; ++i) ASSERT_EQ(uv[2 * i], map.charts[p].uvs[i].x);
    }
    EXPECT_EQ(triangles, chart_triangles);
    EXPECT_FALSE(fs::exists(dir / "scene.gltf.partial"));
    fs::remove_all(dir);
}

}  // namespace
}  // namespace candela::radiosity
