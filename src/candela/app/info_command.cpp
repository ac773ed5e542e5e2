#include <cstdio>

#include "candela/app/commands.h"
#include "candela/app/methods.h"
#include "candela/io/load.h"

namespace candela::app {

namespace {
const char* shape_type_name(scene::ShapeType t) {
    switch (t) {
        case scene::ShapeType::kMesh: return "mesh";
        case scene::ShapeType::kSphere: return "sphere";
        case scene::ShapeType::kQuad: return "quad";
        case scene::ShapeType::kBox: return "box";
        case scene::ShapeType::kQuadric: return "quadric";
        case scene::ShapeType::kDisk: return "disk";
        case scene::ShapeType::kPolygon: return "polygon";
        case scene::ShapeType::kBezier: return "bezier";
    }
    return "?";
}
}  // namespace

int info_command(const std::string& path) {
    scene::Scene s = io::load_scene(path, method_names());
    size_t triangles = 0, vertices = 0;
    for (const scene::Mesh& m : s.meshes) {
        triangles += m.triangle_count();
        vertices += m.positions.size();
    }
    size_t counts[8] = {};
    for (const scene::Shape& sh : s.shapes) ++counts[int(sh.type)];
    Bounds3f b = s.world_bounds();
    std::printf("scene       %s (format version %d)\n", path.c_str(), s.version);
    std::printf("method      %s, %dx%d, %d spp\n", s.settings.method.c_str(), s.settings.width,
                s.settings.height, s.settings.spp);
    std::printf("shapes      %zu (", s.shapes.size());
    const char* sep = "";
    for (int t = 0; t < 8; ++t)
        if (counts[t]) {
            std::printf("%s%zu %s", sep, counts[t], shape_type_name(scene::ShapeType(t)));
            sep = ", ";
        }
    std::printf(")\nmeshes      %zu: %zu triangles, %zu vertices\n", s.meshes.size(), triangles, vertices);
    if (b.empty()) {
        std::printf("bounds      empty\n");
    } else {
        std::printf("bounds      (%g, %g, %g) – (%g, %g, %g)\n", b.lo.x, b.lo.y, b.lo.z, b.hi.x, b.hi.y,
                    b.hi.z);
    }
    const scene::Camera& c = s.camera;
    std::printf("camera      %s at (%g, %g, %g) looking at (%g, %g, %g)",
                c.projection == scene::Camera::Projection::kPerspective ? "perspective" : "orthographic",
                c.position.x, c.position.y, c.position.z, c.look_at.x, c.look_at.y, c.look_at.z);
    if (c.projection == scene::Camera::Projection::kPerspective) std::printf(", fov %g°", c.fov_y_deg);
    std::printf("\nlights      %zu\n", s.lights.size());
    for (size_t i = 0; i < s.lights.size(); ++i) {
        const scene::Light& l = s.lights[i];
        std::printf("  [%zu] %-11s diffuse (%g, %g, %g)", i, scene::light_type_name(l.type),
                    l.diffuse.x, l.diffuse.y, l.diffuse.z);
        if (l.type == scene::LightType::kDirectional)
            std::printf(" direction (%g, %g, %g)", l.direction.x, l.direction.y, l.direction.z);
        else
            std::printf(" at (%g, %g, %g)", l.position.x, l.position.y, l.position.z);
        if (l.type == scene::LightType::kSpot)
            std::printf(" cutoff %g° exponent %g", l.spot_cutoff_deg, l.spot_exponent);
        if (l.type == scene::LightType::kArea)
            std::printf(" %s", l.two_sided ? "two-sided" : "front face");
        if (l.stand_in)
            std::printf(" stand-in for emissive shape %d (local methods and Whitted; the global "
                        "methods integrate the emitter itself)",
                        l.shape);
        std::printf("\n");
    }
    std::printf("materials   %zu\n", s.materials.size());
    for (size_t i = 0; i < s.materials.size(); ++i) {
        const scene::Material& m = s.materials[i];
        std::printf("  [%zu] %-16s kd (%g, %g, %g) ks (%g, %g, %g) shininess %g%s\n", i, m.name.c_str(),
                    m.kd.x, m.kd.y, m.kd.z, m.ks.x, m.ks.y, m.ks.z, m.shininess,
                    m.diffuse_texture >= 0 ? " textured" : "");
    }
    std::printf("textures    %zu\n", s.textures.size());
    const char* fog[] = {"none", "linear", "exp", "exp2"};
    std::printf("fog         %s\n", fog[int(s.fog.mode)]);
    if (!s.approximations.empty()) {
        std::printf("approximations:\n");
        for (const std::string& a : s.approximations) std::printf("  %s\n", a.c_str());
    }
    return 0;
}

}  // namespace candela::app
