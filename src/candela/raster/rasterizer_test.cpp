#include "candela/raster/rasterizer.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "candela/core/parallel.h"

namespace candela::raster {
namespace {

constexpr int kW = 128, kH = 128;

// A vertex at window position (x, y) (pixels, y up) with w = 1: clip = NDC.
Vertex at_window(float x, float y, float z = 0, Vec4f color = {1, 1, 1, 1}) {
    Vertex v;
    v.clip = {2 * x / kW - 1, 2 * y / kH - 1, z, 1};
    v.color[0] = v.color[1] = color;
    return v;
}

// Additive blending of 1 per fragment turns the colour buffer into a write counter.
RasterState counting_state() {
    RasterState s;
    s.depth_test = false;
    s.blend = Blend::kAdd;
    return s;
}

Framebuffer zero_buffer(int spp = 1) {
    Framebuffer fb(kW, kH, spp);
    fb.clear({0, 0, 0, 0});
    return fb;
}

void draw(Framebuffer& fb, const std::vector<Vertex>& v, const std::vector<uint32_t>& idx,
          const RasterState& s) {
    DrawCall d;
    d.vertices = v;
    d.indices = idx;
    draw_triangles(fb, d, s);
}

float snap(float x) { return std::round(x * 256) / 256; }

// A jittered grid of vertices at random 1/256 subpixel positions (some exactly at pixel centres),
// triangulated with random diagonals: inside the rectangle every sample is written exactly once.
void check_grid(int spp, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> jitter(-0.2f, 0.2f);  // quads stay convex
    const int n = 24;
    // The border lies on the 1/256 grid, so some samples fall exactly on it (spp = 5: offset 77).
    const float x0 = snap(10.3f), y0 = snap(9.7f), cell = snap(4.6f);
    std::vector<Vertex> v;
    for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
            float x = x0 + i * cell, y = y0 + j * cell;
            bool border_x = i == 0 || i == n, border_y = j == 0 || j == n;
            if (!border_x)
                x = (rng() % 5 == 0) ? std::floor(x) + 0.5f : snap(x + jitter(rng) * cell);
            if (!border_y)
                y = (rng() % 5 == 0) ? std::floor(y) + 0.5f : snap(y + jitter(rng) * cell);
            v.push_back(at_window(x, y));
        }
    }
    std::vector<uint32_t> idx;
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
            if (rng() & 1) {
                idx.insert(idx.end(), {a, b, d, a, d, c});
            } else {
                idx.insert(idx.end(), {a, b, c, b, d, c});
            }
        }
    }
    Framebuffer fb = zero_buffer(spp);
    draw(fb, v, idx, counting_state());
    const float x1 = x0 + n * cell, y1 = y0 + n * cell;
    int inside = 0;
    for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {
            for (int s = 0; s < spp; ++s) {
                float sx = x + fb.offsets[s].x / 256.0f, sy = y + fb.offsets[s].y / 256.0f;
                // Top-left rule: the left and top (y up) borders are inside, right and bottom not.
                bool in = sx >= x0 && sx < x1 && sy > y0 && sy <= y1;
                float count = fb.color[fb.index(x, y, s)].x;
                ASSERT_EQ(count, in ? 1.0f : 0.0f) << "pixel " << x << "," << y << " sample " << s;
                inside += in;
            }
        }
    }
    EXPECT_GT(inside, 1000 * spp);
}

TEST(RasterizerTest, WatertightJitteredGrid) {
    check_grid(1, 1);
    check_grid(1, 2);
    check_grid(4, 3);
    check_grid(5, 4);
}

TEST(RasterizerTest, WatertightFan) {
    // A fan around a centre at a pixel centre, spokes at random subpixel angles: no sample twice,
    // and every sample well inside the polygon exactly once.
    std::mt19937 rng(7);
    const float cx = 64.5f, cy = 64.5f, radius = 50;
    std::vector<Vertex> v{at_window(cx, cy)};
    const int spokes = 97;
    for (int k = 0; k < spokes; ++k) {
        float a = 2 * kPi * (k + 0.3f * (rng() % 100) / 100.0f) / spokes;
        v.push_back(at_window(snap(cx + radius * std::cos(a)), snap(cy + radius * std::sin(a))));
    }
    std::vector<uint32_t> idx;
    for (int k = 0; k < spokes; ++k)
        idx.insert(idx.end(), {0u, uint32_t(1 + k), uint32_t(1 + (k + 1) % spokes)});
    Framebuffer fb = zero_buffer();
    draw(fb, v, idx, counting_state());
    int ones = 0;
    for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {
            float c = fb.color[fb.index(x, y, 0)].x;
            ASSERT_LE(c, 1.0f) << x << "," << y;
            float r = std::hypot(x + 0.5f - cx, y + 0.5f - cy);
            if (r < radius * std::cos(kPi / spokes * 1.3f) - 0.1f) {
                ASSERT_EQ(c, 1.0f) << x << "," << y;
            }
            ones += c == 1.0f;
        }
    }
    EXPECT_GT(ones, 7000);
}

TEST(RasterizerTest, FillRuleTiesTopLeft) {
    // A square with corners on pixel centres, split along its diagonal: the left edge (x = 10.5)
    // and the top edge (y = 20.5, y up) own their samples, the right and bottom edges do not, and
    // the diagonal through pixel centres belongs to exactly one of the two triangles.
    std::vector<Vertex> v{at_window(10.5f, 10.5f), at_window(20.5f, 10.5f), at_window(20.5f, 20.5f),
                          at_window(10.5f, 20.5f)};
    Framebuffer fb = zero_buffer();
    draw(fb, v, {0, 1, 2, 0, 2, 3}, counting_state());
    for (int y = 0; y < 32; ++y) {
        for (int x = 0; x < 32; ++x) {
            bool in = x >= 10 && x <= 19 && y >= 11 && y <= 20;
            EXPECT_EQ(fb.color[fb.index(x, y, 0)].x, in ? 1.0f : 0.0f) << x << "," << y;
        }
    }
    // The same square wound clockwise (a back face, not culled) covers the same pixels.
    Framebuffer cw = zero_buffer();
    draw(cw, v, {0, 2, 1, 0, 3, 2}, counting_state());
    EXPECT_EQ(std::memcmp(cw.color.data(), fb.color.data(), fb.color.size() * sizeof(Vec4f)), 0);
}

TEST(RasterizerTest, SupersamplingResolvesCoverage) {
    // An edge at x = 10.5 splits pixel 10 between samples: 8 of the 16 samples of a 4×4 grid.
    std::vector<Vertex> v{at_window(0, 0), at_window(10.5f, 0), at_window(10.5f, 40),
                          at_window(0, 40)};
    Framebuffer fb(kW, kH, 16);
    fb.clear({0, 0, 0, 1});
    RasterState s;
    draw(fb, v, {0, 1, 2, 0, 2, 3}, s);
    film::Film f = resolve(fb);
    int row = kH - 1 - 20;
    EXPECT_FLOAT_EQ(f.at(9, row).x, 1.0f);
    EXPECT_FLOAT_EQ(f.at(10, row).x, 0.5f);
    EXPECT_FLOAT_EQ(f.at(11, row).x, 0.0f);
    // Non-square counts use an n-rooks pattern: all rows and columns distinct.
    for (int n : {2, 3, 5, 8}) {
        auto p = sample_pattern(n);
        ASSERT_EQ(int(p.size()), n);
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j) {
                EXPECT_NE(p[i].x, p[j].x);
                EXPECT_NE(p[i].y, p[j].y);
            }
    }
}

// Perspective: eye at the origin, 90° field of view, near 1, far 100, square viewport.
Mat4 test_projection(float n = 1, float f = 100) { return perspective(radians(90), 1, n, f); }

// The eye-space ray through window position (x, y) for test_projection.
Vec3f ray_dir(float x, float y) { return {2 * x / kW - 1, 2 * y / kH - 1, -1}; }

Vertex eye_vertex(const Mat4& proj, Vec3f p, Vec4f color) {
    Vertex v;
    v.clip = proj * Vec4f(p, 1);
    v.eye_pos = p;
    v.color[0] = v.color[1] = color;
    v.fog = std::fabs(p.z);
    return v;
}

// A floor quad y = −1, x ∈ [−X, X], z ∈ [z_back, z_front], coloured by a linear function of the
// eye position: r = (x + X)/2X, g = −z/100.
struct Floor {
    float X, z_front, z_back;
    Vec4f color_at(Vec3f p) const { return {(p.x + X) / (2 * X), -p.z / 100, 0, 1}; }
    std::vector<Vertex> vertices(const Mat4& proj) const {
        std::vector<Vertex> v;
        for (Vec3f p : {Vec3f{-X, -1, z_front}, Vec3f{X, -1, z_front}, Vec3f{X, -1, z_back},
                        Vec3f{-X, -1, z_back}})
            v.push_back(eye_vertex(proj, p, color_at(p)));
        return v;
    }
};

TEST(RasterizerTest, PerspectiveCorrectInterpolation) {
    Floor floor{20, -1.5f, -90};
    Mat4 proj = test_projection();
    Framebuffer fb(kW, kH, 1);
    fb.clear({0, 0, 1, 1});
    draw(fb, floor.vertices(proj), {0, 1, 2, 0, 2, 3}, RasterState{});
    int checked = 0;
    for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {
            Vec3f d = ray_dir(x + 0.5f, y + 0.5f);
            Vec4f c = fb.color[fb.index(x, y, 0)];
            if (d.y >= 0) continue;
            Vec3f p = d * (-1 / d.y);  // ray-plane intersection with y = −1
            bool in = std::fabs(p.x) < floor.X - 0.3f && p.z < floor.z_front - 0.1f &&
                      p.z > floor.z_back + 3;
            if (!in) continue;
            Vec4f e = floor.color_at(p);
            ASSERT_NEAR(c.x, e.x, 2e-4f) << x << "," << y;
            ASSERT_NEAR(c.y, e.y, 2e-4f) << x << "," << y;
            ++checked;
        }
    }
    EXPECT_GT(checked, 3000);
}

TEST(RasterizerTest, NearPlaneClipsInsteadOfDropping) {
    // The floor reaches behind the eye (z = +5, w < 0). With near = 2 the visible part is where
    // the ray hits the floor at a distance along −z of at least 2, i.e. −0.5 ≤ d.y < 0.
    Floor floor{40, 5, -90};
    Mat4 proj = test_projection(2, 100);
    Framebuffer fb(kW, kH, 1);
    fb.clear({0, 0, 1, 1});
    DrawCall d;
    auto v = floor.vertices(proj);
    std::vector<uint32_t> idx{0, 1, 2, 0, 2, 3};
    d.vertices = v;
    d.indices = idx;
    DrawStats st = draw_triangles(fb, d, RasterState{});
    EXPECT_EQ(st.clipped, 2);
    int covered = 0, mismatches = 0;
    for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {
            Vec3f dir = ray_dir(x + 0.5f, y + 0.5f);
            bool drawn = fb.color[fb.index(x, y, 0)].z == 0;
            if (dir.y >= 0) {
                EXPECT_FALSE(drawn);
                continue;
            }
            Vec3f p = dir * (-1 / dir.y);
            bool in = std::fabs(p.x) < floor.X && p.z <= -2 && p.z >= -90;
            bool edge = std::fabs(std::fabs(p.x) - floor.X) < 0.5f || std::fabs(p.z + 2) < 0.05f ||
                        std::fabs(p.z + 90) < 3;
            if (edge) continue;
            if (in != drawn) ++mismatches;
            covered += drawn;
            if (drawn) {  // and the attribute is right right next to the near plane
                Vec4f e = floor.color_at(p);
                EXPECT_NEAR(fb.color[fb.index(x, y, 0)].x, e.x, 5e-4f);
            }
        }
    }
    EXPECT_EQ(mismatches, 0);
    EXPECT_GT(covered, 2500);  // the rows with −0.5 ≤ d.y < 0: about a quarter of the image
}

TEST(RasterizerTest, DepthBufferIsOrderIndependent) {
    Mat4 proj = test_projection();
    auto tri = [&](float z, Vec4f c, float dx) {
        return std::vector<Vertex>{eye_vertex(proj, {-3 + dx, -3, z}, c),
                                   eye_vertex(proj, {3 + dx, -2, z - 1}, c),
                                   eye_vertex(proj, {dx, 3, z + 0.5f}, c)};
    };
    auto near_tri = tri(-5, {1, 0, 0, 1}, 0.5f), far_tri = tri(-9, {0, 1, 0, 1}, -0.5f);
    std::vector<uint32_t> idx{0, 1, 2};
    Framebuffer a(kW, kH, 1), b(kW, kH, 1);
    a.clear({0, 0, 0, 1});
    b.clear({0, 0, 0, 1});
    draw(a, near_tri, idx, RasterState{});
    draw(a, far_tri, idx, RasterState{});
    draw(b, far_tri, idx, RasterState{});
    draw(b, near_tri, idx, RasterState{});
    EXPECT_EQ(std::memcmp(a.color.data(), b.color.data(), a.color.size() * sizeof(Vec4f)), 0);
    EXPECT_EQ(std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)), 0);
    EXPECT_EQ(a.color[a.index(64, 64, 0)].x, 1.0f);  // the near one in the middle
    // Window depth at the centre: the near plane of z_eye ≈ −5.x maps to (f+n)/(f−n) − 2fn/...
    float d = a.depth[a.index(64, 64, 0)];
    EXPECT_GT(d, 0.5f);
    EXPECT_LT(d, 1.0f);
}

TEST(RasterizerTest, FlatUsesLastVertex) {
    std::vector<Vertex> v{at_window(10, 10, 0, {1, 0, 0, 1}), at_window(60, 12, 0, {0, 1, 0, 1}),
                          at_window(30, 50, 0, {0, 0, 1, 1})};
    RasterState s;
    s.shade_model = ShadeModel::kFlat;
    Framebuffer fb = zero_buffer();
    draw(fb, v, {0, 1, 2}, s);
    Framebuffer rot = zero_buffer();
    draw(rot, v, {1, 2, 0}, s);  // same triangle, vertex 0 (red) last
    int n = 0;
    for (int i = 0; i < kW * kH; ++i) {
        if (fb.color[i].w == 0) continue;
        ++n;
        ASSERT_EQ(fb.color[i].z, 1.0f);
        ASSERT_EQ(fb.color[i].x, 0.0f);
        ASSERT_EQ(rot.color[i].x, 1.0f);
    }
    EXPECT_GT(n, 500);
    // Smooth shading interpolates instead: at vertex 0's neighbourhood it is mostly red.
    Framebuffer sm = zero_buffer();
    draw(sm, v, {0, 1, 2}, RasterState{});
    EXPECT_GT(sm.color[sm.index(12, 12, 0)].x, 0.8f);
}

TEST(RasterizerTest, FlatProvokingVertexSurvivesClipping) {
    Mat4 proj = test_projection(2, 100);
    std::vector<Vertex> v{eye_vertex(proj, {-5, -1, 3}, {1, 0, 0, 1}),
                          eye_vertex(proj, {5, -1, 3}, {0, 1, 0, 1}),
                          eye_vertex(proj, {0, -1, -50}, {0, 0, 1, 1})};
    RasterState s;
    s.shade_model = ShadeModel::kFlat;
    Framebuffer fb = zero_buffer();
    draw(fb, v, {0, 1, 2}, s);
    int n = 0;
    for (const Vec4f& c : fb.color) {
        if (c.w == 0) continue;
        ++n;
        ASSERT_EQ(c.z, 1.0f);
    }
    EXPECT_GT(n, 50);
}

TEST(RasterizerTest, BackFaceCulling) {
    std::vector<Vertex> v{at_window(10, 10), at_window(60, 12), at_window(30, 50)};
    auto count = [&](std::vector<uint32_t> idx, CullFace cull, bool ccw) {
        RasterState s = counting_state();
        s.cull = cull;
        s.front_ccw = ccw;
        Framebuffer fb = zero_buffer();
        draw(fb, v, idx, s);
        int n = 0;
        for (const Vec4f& c : fb.color) n += c.x > 0;
        return n;
    };
    int all = count({0, 1, 2}, CullFace::kNone, true);
    EXPECT_GT(all, 500);
    EXPECT_EQ(count({0, 1, 2}, CullFace::kBack, true), all);  // CCW: front
    EXPECT_EQ(count({0, 2, 1}, CullFace::kBack, true), 0);    // CW: back, culled
    EXPECT_EQ(count({0, 2, 1}, CullFace::kNone, true), all);
    EXPECT_EQ(count({0, 1, 2}, CullFace::kFront, true), 0);
    EXPECT_EQ(count({0, 1, 2}, CullFace::kBack, false), 0);  // glFrontFace(GL_CW)
    EXPECT_EQ(count({0, 1, 2}, CullFace::kFrontAndBack, true), 0);
}

TEST(RasterizerTest, TwoSidedPicksBackColour) {
    std::vector<Vertex> v{at_window(10, 10), at_window(60, 12), at_window(30, 50)};
    for (Vertex& x : v) {
        x.color[0] = {1, 0, 0, 1};
        x.color[1] = {0, 1, 0, 1};
    }
    for (bool two_sided : {false, true}) {
        RasterState s;
        s.two_sided = two_sided;
        Framebuffer fb = zero_buffer();
        draw(fb, v, {0, 2, 1}, s);  // clockwise: a back face
        Vec4f c = fb.color[fb.index(30, 25, 0)];
        EXPECT_EQ(c.x, two_sided ? 0.0f : 1.0f);
        EXPECT_EQ(c.y, two_sided ? 1.0f : 0.0f);
        Framebuffer front = zero_buffer();
        draw(front, v, {0, 1, 2}, s);
        EXPECT_EQ(front.color[front.index(30, 25, 0)].x, 1.0f);
    }
}

// Reference fog factors written from GL 2.1 eqs. 3.26–3.28.
float ref_fog(scene::Fog::Mode m, float z, float density, float start, float end) {
    float f = m == scene::Fog::Mode::kLinear ? (end - z) / (end - start)
              : m == scene::Fog::Mode::kExp  ? std::exp(-density * z)
                                             : std::exp(-(density * z) * (density * z));
    return std::clamp(f, 0.0f, 1.0f);
}

TEST(RasterizerTest, FogPerFragmentMatchesFormula) {
    // The fog coordinate runs linearly from 0 at x = 0 to 8 at x = 128 (w = 1, so screen-linear).
    for (auto mode : {scene::Fog::Mode::kLinear, scene::Fog::Mode::kExp, scene::Fog::Mode::kExp2}) {
        std::vector<Vertex> v{at_window(0, 0), at_window(128, 0), at_window(128, 128),
                              at_window(0, 128)};
        for (Vertex& x : v) {
            x.color[0] = x.color[1] = {0.9f, 0.6f, 0.3f, 1};
            x.fog = (x.clip.x + 1) * 4;
        }
        RasterState s;
        s.fog.fog.mode = mode;
        s.fog.fog.color = {0.1f, 0.2f, 0.7f};
        s.fog.fog.density = 0.35f;
        s.fog.fog.start = 1;
        s.fog.fog.end = 6;
        Framebuffer fb = zero_buffer();
        draw(fb, v, {0, 1, 2, 0, 2, 3}, s);
        for (int x = 0; x < kW; x += 7) {
            float z = (x + 0.5f) / 16;
            float f = ref_fog(mode, z, 0.35f, 1, 6);
            Vec4f c = fb.color[fb.index(x, 40, 0)];
            ASSERT_NEAR(c.x, f * 0.9f + (1 - f) * 0.1f, 1e-5f) << x;
            ASSERT_NEAR(c.z, f * 0.3f + (1 - f) * 0.7f, 1e-5f) << x;
        }
        // Per-vertex fog interpolates the vertex factors instead (differs for the exponentials).
        for (Vertex& x : v) x.fog = ref_fog(mode, x.fog, 0.35f, 1, 6);
        s.fog.per_vertex = true;
        Framebuffer pv = zero_buffer();
        draw(pv, v, {0, 1, 2, 0, 2, 3}, s);
        float f0 = ref_fog(mode, 0, 0.35f, 1, 6), f1 = ref_fog(mode, 8, 0.35f, 1, 6);
        float t = 64.5f / 128, f = f0 + (f1 - f0) * t;
        EXPECT_NEAR(pv.color[pv.index(64, 40, 0)].x, f * 0.9f + (1 - f) * 0.1f, 1e-5f);
    }
}

TEST(RasterizerTest, MipMapLevelFromPixelDerivatives) {
    // A 64×64 one-texel checker on a 32×32 pixel square: 2 texels per pixel, λ = 1. Texcoords are
    // offset so that pixel centres hit texel centres: without mip-maps a pixel shows one texel (0
    // or 1); with them level 1, uniformly 0.5.
    scene::Texture tex;
    tex.width = tex.height = 64;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            float c = static_cast<float>((x + y) % 2);
            tex.rgba.insert(tex.rgba.end(), {c, c, c, 1});
        }
    auto quad = [&](std::vector<Vertex>& v) {
        v = {at_window(0, 0), at_window(32, 0), at_window(32, 32), at_window(0, 32)};
        for (Vertex& x : v) {
            float px = (x.clip.x + 1) * kW / 2, py = (x.clip.y + 1) * kH / 2;
            x.uv = {(2 * px - 0.5f) / 64, (2 * py - 0.5f) / 64};
        }
    };
    std::vector<Vertex> v;
    quad(v);
    for (bool mip : {false, true}) {
        MipTexture t = build_mip_texture(tex, mip);
        RasterState s;
        s.texture = &t;
        Framebuffer fb = zero_buffer();
        draw(fb, v, {0, 1, 2, 0, 2, 3}, s);
        for (int y = 0; y < 32; y += 3) {
            for (int x = 0; x < 32; x += 3) {
                float c = fb.color[fb.index(x, y, 0)].x;
                if (mip) {
                    ASSERT_NEAR(c, 0.5f, 1e-4f);
                } else {
                    // Texel (2x, 2y) in GL order; the scene texture is flipped: row 63 − 2y.
                    float e = static_cast<float>((2 * x + 63 - 2 * y) % 2);
                    ASSERT_NEAR(c, e, 1e-3f) << x << "," << y;
                }
            }
        }
    }
}

TEST(RasterizerTest, BitIdenticalAcrossThreadCounts) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1.2f, 1.2f), z(-0.9f, 0.9f), c(0, 1);
    std::vector<Vertex> v;
    std::vector<uint32_t> idx;
    for (int t = 0; t < 3000; ++t) {
        Vec3f centre{u(rng), u(rng), z(rng)};
        for (int k = 0; k < 3; ++k) {
            Vertex x;
            x.clip = {centre.x + 0.2f * u(rng), centre.y + 0.2f * u(rng), centre.z + 0.1f * z(rng),
                      1};
            x.color[0] = x.color[1] = {c(rng), c(rng), c(rng), 1};
            v.push_back(x);
            idx.push_back(static_cast<uint32_t>(v.size() - 1));
        }
    }
    auto render = [&](int threads) {
        set_thread_count(threads);
        Framebuffer fb(200, 150, 4);
        fb.clear({0, 0, 0, 1});
        RasterState s;
        s.tile_size = 16;
        DrawCall d;
        d.vertices = v;
        d.indices = idx;
        draw_triangles(fb, d, s);
        return fb;
    };
    Framebuffer a = render(1), b = render(2);
    set_thread_count(0);
    EXPECT_EQ(std::memcmp(a.color.data(), b.color.data(), a.color.size() * sizeof(Vec4f)), 0);
    EXPECT_EQ(std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)), 0);
    int drawn = 0;
    for (float d : a.depth) drawn += d < 1;
    EXPECT_GT(drawn, 10000);
}

// The RGB target (one sample per pixel, rows top down, as the renderer's film) holds exactly the
// RGB of the RGBA framebuffer for every blend mode, and a DrawScratch reused across draws of other
// sizes changes nothing.
TEST(RasterizerTest, RgbTargetAndScratchReuseMatchFramebuffer) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-1.2f, 1.2f), z(-0.9f, 0.9f), c(0, 1);
    std::vector<Vertex> v;
    std::vector<uint32_t> idx;
    for (int t = 0; t < 2000; ++t) {
        Vec3f centre{u(rng), u(rng), z(rng)};
        for (int k = 0; k < 3; ++k) {
            Vertex x;
            x.clip = {centre.x + 0.3f * u(rng), centre.y + 0.3f * u(rng), centre.z + 0.1f * z(rng),
                      1};
            x.color[0] = {c(rng), c(rng), c(rng), c(rng)};
            x.color[1] = {c(rng), c(rng), c(rng), c(rng)};
            v.push_back(x);
            idx.push_back(static_cast<uint32_t>(v.size() - 1));
        }
    }
    DrawCall d;
    d.vertices = v;
    d.indices = idx;
    DrawScratch scratch;
    for (Blend blend : {Blend::kNone, Blend::kAdd, Blend::kAlpha}) {
        for (int threads : {1, 2}) {
            set_thread_count(threads);
            RasterState s;
            s.blend = blend;
            s.two_sided = true;
            s.tile_size = 16;
            const int w = 170, h = 120;
            Framebuffer fb(w, h, 1, {0.1f, 0.2f, 0.3f, 1});
            draw_triangles(fb, d, s);
            // Another draw of another size through the same scratch first.
            Framebuffer other(61, 203, 4);
            draw_triangles(render_target(other), d, s, scratch);

            std::vector<Vec3f> rgb(size_t(w) * h, Vec3f{0.1f, 0.2f, 0.3f});
            std::vector<float> depth(size_t(w) * h, 1.0f);
            RenderTarget t;
            t.width = w;
            t.height = h;
            t.offsets = fb.offsets.data();
            t.depth = depth.data();
            t.rgb_top_down = rgb.data();
            DrawStats st = draw_triangles(t, d, s, scratch);
            EXPECT_EQ(st.triangles, 2000);
            int drawn = 0;
            for (int y = 0; y < h; ++y) {
                for (int x = 0; x < w; ++x) {
                    Vec4f a = fb.color[fb.index(x, y, 0)];
                    Vec3f b = rgb[size_t(h - 1 - y) * w + x];
                    ASSERT_EQ(std::memcmp(&a, &b, sizeof(Vec3f)), 0) << x << "," << y;
                    ASSERT_EQ(fb.depth[fb.index(x, y, 0)], depth[size_t(y) * w + x]);
                    drawn += depth[size_t(y) * w + x] < 1;
                }
            }
            EXPECT_GT(drawn, 5000);
            // A second frame through the warm scratch is the first one again.
            Framebuffer again(w, h, 1, {0.1f, 0.2f, 0.3f, 1});
            draw_triangles(render_target(again), d, s, scratch);
            EXPECT_EQ(std::memcmp(again.color.data(), fb.color.data(),
                                  fb.color.size() * sizeof(Vec4f)),
                      0);
        }
    }
    set_thread_count(0);
}

}  // namespace
}  // namespace candela::raster
