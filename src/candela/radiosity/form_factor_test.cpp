// Form factors against closed forms from Howell's catalogue ("A Catalog of Radiation Heat
// Transfer Configuration Factors", cases C-11, C-14, C-40 and B-3), for each of the three
// methods, plus reciprocity and closed-enclosure row sums.
#include "candela/radiosity/form_factor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

namespace candela::radiosity {
namespace {

constexpr double kPiD = 3.14159265358979323846;

// C-11: parallel coaxial rectangles a × b, distance c.
double parallel_rectangles(double a, double b, double c) {
    double x = a / c, y = b / c;
    double s = std::log(std::sqrt((1 + x * x) * (1 + y * y) / (1 + x * x + y * y))) +
               x * std::sqrt(1 + y * y) * std::atan(x / std::sqrt(1 + y * y)) +
               y * std::sqrt(1 + x * x) * std::atan(y / std::sqrt(1 + x * x)) - x * std::atan(x) -
               y * std::atan(y);
    return 2 / (kPiD * x * y) * s;
}

// C-14: perpendicular rectangles sharing an edge of length l; from the w-wide one to the h-high.
double perpendicular_rectangles(double l, double w, double h) {
    double W = w / l, H = h / l, w2 = W * W, h2 = H * H, s = std::sqrt(w2 + h2);
    double t1 = W * std::atan(1 / W) + H * std::atan(1 / H) - s * std::atan(1 / s);
    double l1 = std::log((1 + w2) * (1 + h2) / (1 + w2 + h2));
    double l2 = w2 * std::log(w2 * (1 + w2 + h2) / ((1 + w2) * (w2 + h2)));
    double l3 = h2 * std::log(h2 * (1 + h2 + w2) / ((1 + h2) * (h2 + w2)));
    return (t1 + 0.25 * (l1 + l2 + l3)) / (kPiD * W);
}

// C-40: coaxial parallel disks, from radius r1 to radius r2 at distance h.
double coaxial_disks(double r1, double r2, double h) {
    double R1 = r1 / h, R2 = r2 / h, X = 1 + (1 + R2 * R2) / (R1 * R1);
    return 0.5 * (X - std::sqrt(X * X - 4 * (R2 / R1) * (R2 / R1)));
}

// B-3: a differential element to a parallel rectangle a × b with one corner above it at c.
double point_to_corner_rectangle(double a, double b, double c) {
    double A = a / c, B = b / c;
    return (A / std::sqrt(1 + A * A) * std::atan(B / std::sqrt(1 + A * A)) +
            B / std::sqrt(1 + B * B) * std::atan(A / std::sqrt(1 + B * B))) /
           (2 * kPiD);
}

Polygon quad(Vec3f a, Vec3f b, Vec3f c, Vec3f d) {
    Polygon p;
    p.p[0] = a, p.p[1] = b, p.p[2] = c, p.p[3] = d;
    p.n = 4;
    return p;
}

// A disk meshed as `rings` annuli of `sectors` trapezoids (the centre ring triangles), the
// polygon enlarged to the disk's area. Facing `up` (+1: +z) at height z.
void add_disk(Mesh& mesh, float radius, float z, bool up, int rings, int sectors) {
    const float k = std::sqrt(2 * kPi / (sectors * std::sin(2 * kPi / sectors)));
    auto at = [&](int ring, int s) {
        float r = radius * k * float(ring) / rings, a = 2 * kPi * float(s) / sectors;
        return Vec3f{r * std::cos(a), r * std::sin(a), z};
    };
    for (int ring = 0; ring < rings; ++ring)
        for (int s = 0; s < sectors; ++s) {
            Polygon p;
            if (ring == 0) {
                p.n = 3;
                p.p[0] = at(0, 0), p.p[1] = at(1, s), p.p[2] = at(1, s + 1);
            } else {
                p = quad(at(ring, s), at(ring + 1, s), at(ring + 1, s + 1), at(ring, s + 1));
            }
            if (!up) std::swap(p.p[1], p.p[p.n - 1]);
            add_surface(mesh, p, {}, Vec3f(0.5f));
        }
}

FormFactorOptions fine(FormFactorMethod m) {
    FormFactorOptions o;
    o.method = m;
    o.hemicube_resolution = 256;
    o.ray_samples = 256;
    o.points = m == FormFactorMethod::kHemicube ? 8 : 10;
    return o;
}

// Σ over the patches in [a0, a1) and elements of the patches in [b0, b1) of A_p F_{p→e} / A.
double group_factor(const Mesh& mesh, const FormFactorOptions& o, int a0, int a1, int b0, int b1) {
    FormFactors ff(mesh, o);
    std::vector<float> row(mesh.elements.size());
    double sum = 0, area = 0;
    for (int p = a0; p < a1; ++p) {
        ff.row(p, row);
        area += mesh.patches[p].area;
        for (int q = b0; q < b1; ++q) {
            const Patch& patch = mesh.patches[q];
            for (int e = patch.first_element; e < patch.first_element + patch.element_count; ++e)
                sum += double(row[e]) * mesh.patches[p].area;
        }
    }
    return sum / area;
}

class FormFactorMethods : public ::testing::TestWithParam<FormFactorMethod> {};

TEST(FormFactor, PointToPolygonMatchesCornerFormula) {
    for (float c : {0.25f, 1.0f, 3.0f}) {
        Polygon r = quad({0, 0, c}, {0, 2, c}, {1, 2, c}, {1, 0, c});  // facing −z
        double f = point_to_polygon({0, 0, 0}, {0, 0, 1}, r);
        EXPECT_NEAR(f, point_to_corner_rectangle(1, 2, c), 2e-6) << "c = " << c;
    }
    // Facing away, or behind the receiver: nothing.
    Polygon away = quad({0, 0, 1}, {1, 0, 1}, {1, 2, 1}, {0, 2, 1});
    EXPECT_EQ(point_to_polygon({0, 0, 0}, {0, 0, 1}, away), 0.0f);
    Polygon behind = quad({0, 0, -1}, {0, 2, -1}, {1, 2, -1}, {1, 0, -1});
    EXPECT_EQ(point_to_polygon({0, 0, 0}, {0, 0, 1}, behind), 0.0f);
}

TEST_P(FormFactorMethods, ParallelRectangles) {
    for (auto [a, b, c] : {std::tuple{1.0f, 1.0f, 1.0f}, std::tuple{2.0f, 1.0f, 0.5f}}) {
        Mesh mesh;
        add_surface(mesh, quad({0, 0, 0}, {a, 0, 0}, {a, b, 0}, {0, b, 0}), {}, Vec3f(0.5f));
        add_surface(mesh, quad({0, 0, c}, {0, b, c}, {a, b, c}, {a, 0, c}), {}, Vec3f(0.5f));
        finish_mesh(mesh);
        double expect = parallel_rectangles(a, b, c);
        EXPECT_NEAR(group_factor(mesh, fine(GetParam()), 0, 1, 1, 2), expect, 0.01 * expect)
            << a << " x " << b << " at " << c;
    }
}

TEST_P(FormFactorMethods, PerpendicularRectanglesSharingAnEdge) {
    // Common edge along x (length 1); receiver in the z = 0 plane (w = 1 along y), the other in
    // the y = 0 plane rising h along z.
    for (float h : {1.0f, 0.5f}) {
        Mesh mesh;
        add_surface(mesh, quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}), {}, Vec3f(0.5f));
        add_surface(mesh, quad({0, 0, 0}, {0, 0, h}, {1, 0, h}, {1, 0, 0}), {}, Vec3f(0.5f));
        finish_mesh(mesh);
        double expect = perpendicular_rectangles(1, 1, h);
        EXPECT_NEAR(group_factor(mesh, fine(GetParam()), 0, 1, 1, 2), expect, 0.01 * expect)
            << "h = " << h;
    }
}

TEST_P(FormFactorMethods, CoaxialDisks) {
    Mesh mesh;
    add_disk(mesh, 1.0f, 0.0f, true, 3, 48);
    int half = static_cast<int>(mesh.patches.size());
    add_disk(mesh, 0.5f, 1.0f, false, 3, 48);
    finish_mesh(mesh);
    FormFactorOptions o = fine(GetParam());
    o.hemicube_resolution = 192;
    o.points = GetParam() == FormFactorMethod::kHemicube ? 1 : 2;
    o.ray_samples = 16;
    double expect = coaxial_disks(1.0, 0.5, 1.0);
    int n = static_cast<int>(mesh.patches.size());
    EXPECT_NEAR(group_factor(mesh, o, 0, half, half, n), expect, 0.01 * expect);
}

TEST_P(FormFactorMethods, Reciprocity) {
    // Two unequal rectangles, tilted towards each other.
    Mesh mesh;
    add_surface(mesh, quad({0, 0, 0}, {1.5f, 0, 0}, {1.5f, 1, 0}, {0, 1, 0}), {}, Vec3f(0.5f));
    add_surface(mesh, quad({0.2f, 0.3f, 1}, {0.2f, 0.9f, 1.2f}, {0.7f, 0.9f, 1.2f}, {0.7f, 0.3f, 1}),
                {}, Vec3f(0.5f));
    finish_mesh(mesh);
    FormFactorOptions o = fine(GetParam());
    double f01 = group_factor(mesh, o, 0, 1, 1, 2), f10 = group_factor(mesh, o, 1, 2, 0, 1);
    double a0 = mesh.patches[0].area, a1 = mesh.patches[1].area;
    EXPECT_GT(f01, 0.01);
    EXPECT_NEAR(a0 * f01, a1 * f10, 0.01 * a0 * f01);
}

TEST_P(FormFactorMethods, ClosedEnclosureRowsSumToOne) {
    // The inside of a unit cube, each face one patch of 3 × 3 elements.
    Mesh mesh;
    const Vec3f c[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                        {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    const int faces[6][4] = {{0, 1, 2, 3}, {4, 7, 6, 5}, {0, 4, 5, 1},
                             {3, 2, 6, 7}, {0, 3, 7, 4}, {1, 5, 6, 2}};
    for (const auto& f : faces)
        add_surface(mesh, quad(c[f[0]], c[f[1]], c[f[2]], c[f[3]]), {}, Vec3f(0.5f), 0, 1.0f / 3);
    finish_mesh(mesh);
    FormFactorOptions o = fine(GetParam());
    o.points = 3;
    o.ray_samples = 64;
    o.hemicube_resolution = 128;
    FormFactors ff(mesh, o);
    std::vector<float> row(mesh.elements.size());
    for (int p = 0; p < 6; ++p) {
        ff.row(p, row);
        double sum = std::accumulate(row.begin(), row.end(), 0.0);
        EXPECT_NEAR(sum, 1.0, 0.01) << "patch " << p;
    }
}

TEST_P(FormFactorMethods, ASurfaceListedTwiceIsMeshedOnce) {
    // A unit square light under a parallel unit square at height 1 that the scene lists twice
    // (as McGuire's Cornell box lists a side of each box again as its "bottom"), plus the
    // receiver's mirror image (its back side, a different surface). Two coincident copies would
    // split what one surface receives: a ray cast gives each copy the whole factor (the row
    // sums to twice C-11), an item buffer gives every pixel to one copy and none to the other.
    scene::Scene scene;
    scene.materials.resize(2);
    scene.materials[0].ke = Vec3f(1);
    scene.materials[1].kd = Vec3f(0.5f);
    scene::Shape light;
    light.type = scene::ShapeType::kQuad;
    light.center = {0, 0, 0};
    light.u = {1, 0, 0};
    light.v = {0, 0, -1};  // facing +y
    light.material = 0;
    scene::Shape down = light;
    down.center = {0, 1, 0};
    down.v = {0, 0, 1};  // facing −y, towards the light
    down.material = 1;
    scene::Shape up = down;
    up.v = {0, 0, -1};
    scene.shapes = {light, down, down, up};
    MeshOptions mo;
    mo.patch_size = 0.5f;
    mo.element_size = 0.25f;
    const Mesh mesh = build_mesh(scene, mo);
    EXPECT_NEAR(mesh.total_area(), 3.0f, 1e-4f) << "the light, the receiver and its back side";
    ASSERT_EQ(mesh.patches[0].shape, 0);
    ASSERT_EQ(mesh.patches[0].element_count, 16);  // one emitter patch of 4 × 4 elements

    FormFactorOptions o = fine(GetParam());
    o.points = GetParam() == FormFactorMethod::kHemicube ? 4 : 3;
    o.ray_samples = 64;
    FormFactors ff(mesh, o);
    std::vector<float> row(mesh.elements.size());
    ff.row(0, row);
    double sum = 0;
    for (size_t e = 0; e < mesh.elements.size(); ++e) {
        const Element& el = mesh.elements[e];
        if (el.patch == 0) continue;
        sum += row[e];
        // Reference: F_{p→e} = (A_e / A_p) F_{e→p}, F_{e→p} the exact point-to-polygon factor
        // averaged over 8 × 8 points of the element (nothing occludes here).
        double ref = 0;
        for (int j = 0; j < 8; ++j)
            for (int i = 0; i < 8; ++i)
                ref += point_to_polygon(point_at(el.poly, (i + 0.5f) / 8, (j + 0.5f) / 8),
                                        el.normal, mesh.patches[0].poly) / 64.0;
        ref *= el.area / mesh.patches[0].area;
        EXPECT_NEAR(row[e], ref, 0.05 * ref + 1e-5) << "element " << e << " of shape "
                                                    << mesh.patches[size_t(el.patch)].shape;
    }
    const double expect = parallel_rectangles(1, 1, 1);
    EXPECT_NEAR(sum, expect, 0.01 * expect);
}

INSTANTIATE_TEST_SUITE_P(, FormFactorMethods,
                         ::testing::Values(FormFactorMethod::kHemicube, FormFactorMethod::kRayCast,
                                           FormFactorMethod::kAnalytic),
                         [](const auto& info) { return std::string(method_name(info.param)); });

}  // namespace
}  // namespace candela::radiosity
