// Scene → Candela JSON (scene_json.h, scene_to_json): every field the JSON format has a key for,
// numbers in their shortest form that reads back as the same float, meshes as binary PLY files
// beside the scene.
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "candela/core/error.h"
#include "candela/io/scene_json.h"

namespace candela::io {

namespace fs = std::filesystem;

namespace {

using ojson = nlohmann::ordered_json;

// The shortest decimal that reads back as `f` (to_chars' round-trip guarantee), as the double
// nlohmann writes again in its own shortest form: the file shows 0.1, not 0.100000001490116.
double num(float f) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, f);
    *r.ptr = '\0';
    return std::strtod(buf, nullptr);
}
ojson vec(Vec3f v) { return ojson::array({num(v.x), num(v.y), num(v.z)}); }
ojson vec2(Vec2f v) { return ojson::array({num(v.x), num(v.y)}); }

void put_f32(std::vector<uint8_t>* out, float f) {
    uint8_t b[4];
    std::memcpy(b, &f, 4);  // little endian hosts (x86-64, arm64)
    out->insert(out->end(), b, b + 4);
}

// A binary little-endian PLY that io::read_ply reads back as the same mesh.
std::vector<uint8_t> ply_bytes(const scene::Mesh& m) {
    const bool normals = m.normals.size() == m.positions.size() && !m.normals.empty();
    const bool uvs = m.uvs.size() == m.positions.size() && !m.uvs.empty();
    std::string h = "ply\nformat binary_little_endian 1.0\ncomment written by candela convert\n";
    h += "element vertex " + std::to_string(m.positions.size()) + "\n";
    h += "property float x\nproperty float y\nproperty float z\n";
    if (normals) h += "property float nx\nproperty float ny\nproperty float nz\n";
    if (uvs) h += "property float u\nproperty float v\n";
    h += "element face " + std::to_string(m.triangle_count()) + "\n";
    h += "property list uchar int vertex_indices\nend_header\n";
    std::vector<uint8_t> out(h.begin(), h.end());
    for (size_t i = 0; i < m.positions.size(); ++i) {
        for (int k = 0; k < 3; ++k) put_f32(&out, m.positions[i][k]);
        if (normals)
            for (int k = 0; k < 3; ++k) put_f32(&out, m.normals[i][k]);
        if (uvs) {
            put_f32(&out, m.uvs[i].x);
            put_f32(&out, m.uvs[i].y);
        }
    }
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        out.push_back(3);
        for (int k = 0; k < 3; ++k) {
            const int32_t ix = int32_t(m.indices[3 * t + size_t(k)]);
            uint8_t b[4];
            std::memcpy(b, &ix, 4);
            out.insert(out.end(), b, b + 4);
        }
    }
    return out;
}

const char* model_name(scene::BsdfModel m) {
    switch (m) {
        case scene::BsdfModel::kAuto: return "auto";
        case scene::BsdfModel::kLambert: return "lambert";
        case scene::BsdfModel::kPhong: return "phong";
        case scene::BsdfModel::kBlinnPhong: return "blinn-phong";
        case scene::BsdfModel::kConductor: return "conductor";
        case scene::BsdfModel::kDielectric: return "dielectric";
        case scene::BsdfModel::kMetallicRoughness: return "metallic-roughness";
        case scene::BsdfModel::kMeasured: return "measured";
    }
    return "auto";
}

class Writer {
public:
    Writer(const scene::Scene& s, const std::string& json_path)
        : s_(s), dir_(fs::absolute(json_path).parent_path()) {
        stem_ = fs::path(json_path).stem().string();
    }

    JsonExport write() {
        ojson root;
        root["version"] = 1;
        root["camera"] = camera();
        root["render"] = render();
        root["global_ambient"] = vec(s_.global_ambient);
        root["background"] = vec(s_.background);
        if (s_.environment.texture >= 0) {
            root["environment"] = {{"map", texture_path(s_.environment.texture, "environment")},
                                   {"intensity", num(s_.environment.intensity)},
                                   {"rotation", num(s_.environment.rotation_deg)}};
        }
        if (s_.fog.mode != scene::Fog::Mode::kNone) root["fog"] = fog();
        // Area lights bring their own quad and material back (docs/scene-format.md, Lights):
        // their shapes, and materials no other shape uses, are left out.
        std::set<int> light_shapes;
        for (const scene::Light& l : s_.lights)
            if (l.type == scene::LightType::kArea && !l.stand_in && l.shape >= 0)
                light_shapes.insert(l.shape);
        std::set<int> used;
        for (size_t i = 0; i < s_.shapes.size(); ++i)
            if (!light_shapes.count(int(i))) used.insert(s_.shapes[i].material);
        names_.resize(s_.materials.size());
        std::set<std::string> taken;
        for (size_t i = 0; i < s_.materials.size(); ++i) {
            std::string n = s_.materials[i].name.empty() ? "material" : s_.materials[i].name;
            for (int k = 2; taken.count(n); ++k)
                n = (s_.materials[i].name.empty() ? "material" : s_.materials[i].name) + "#" +
                    std::to_string(k);
            taken.insert(n);
            names_[i] = n;
        }
        ojson mats = ojson::array();
        for (size_t i = 0; i < s_.materials.size(); ++i) {
            const bool light_only = !used.count(int(i)) && light_material(int(i), light_shapes);
            if (!light_only) mats.push_back(material(int(i)));
        }
        root["materials"] = mats;
        ojson shapes = ojson::array();
        for (size_t i = 0; i < s_.shapes.size(); ++i)
            if (!light_shapes.count(int(i))) shapes.push_back(shape(s_.shapes[i], i));
        root["shapes"] = shapes;
        ojson lights = ojson::array();
        int stand_ins = 0;
        for (const scene::Light& l : s_.lights) {
            if (l.stand_in) {
                ++stand_ins;
                continue;
            }
            lights.push_back(light(l));
        }
        if (stand_ins > 0)
            warn(s_.source_path + ": " + std::to_string(stand_ins) +
                 " stand-in light(s) of emissive shapes (the local methods' and Whitted's, "
                 "io::add_model_lights) are not written: the JSON has no key for them");
        root["lights"] = lights;
        out_.json = root.dump(2) + "\n";
        return std::move(out_);
    }

private:
    [[noreturn]] void cannot(const std::string& what) const {
        throw Error(s_.source_path, 0, 0,
                    "cannot write " + what + " as Candela JSON (the format has no key for it)");
    }
    bool light_material(int m, const std::set<int>& light_shapes) const {
        for (int si : light_shapes)
            if (s_.shapes[size_t(si)].material == m) return true;
        return false;
    }
    std::string rel(const std::string& path) const {
        std::error_code ec;
        const fs::path abs = fs::absolute(path, ec);
        const fs::path r = fs::relative(abs, dir_, ec);
        return (ec || r.empty()) ? abs.string() : r.generic_string();
    }
    std::string texture_path(int t, const std::string& what) const {
        if (t < 0 || t >= int(s_.textures.size())) cannot(what + ": a texture index out of range");
        const std::string& p = s_.textures[size_t(t)].path;
        if (p.empty() || !fs::is_regular_file(p))
            cannot(what + ": texture \"" + p + "\", which is not an image file of its own "
                          "(embedded or generated)");
        return rel(p);
    }

    ojson camera() const {
        const scene::Camera& c = s_.camera;
        ojson j;
        const bool persp = c.projection == scene::Camera::Projection::kPerspective;
        j["type"] = persp ? "perspective" : "orthographic";
        j["position"] = vec(c.position);
        j["look_at"] = vec(c.look_at);
        j["up"] = vec(c.up);
        if (persp) {
            j["fov"] = num(c.fov_y_deg);
        } else {
            j["height"] = num(c.ortho_height);
        }
        if (c.aspect > 0) j["aspect"] = num(c.aspect);
        j["near"] = num(c.z_near);
        j["far"] = num(c.z_far);
        return j;
    }

    ojson render() const {
        const scene::RenderSettings& r = s_.settings;
        ojson j;
        j["method"] = r.method;
        j["width"] = r.width;
        j["height"] = r.height;
        j["spp"] = r.spp;
        j["seed"] = r.seed;
        j["highlight"] = r.highlight == scene::Highlight::kPhong ? "phong" : "blinn-phong";
        j["local_viewer"] = r.local_viewer;
        j["two_sided_lighting"] = r.two_sided_lighting;
        j["flat_color_at"] = r.flat_color_at == scene::FlatColorAt::kCentroid ? "centroid" : "provoking";
        static const char* kNormals[] = {"file", "face", "average", "area", "angle"};
        j["normals"] = kNormals[int(r.normals)];
        j["crease_angle"] = num(r.crease_angle_deg);
        j["fog_per_vertex"] = r.fog_per_vertex;
        j["cull_back_faces"] = r.cull_back_faces;
        j["mipmaps"] = r.textures_mipmapped;
        j["exposure"] = num(r.exposure);
        j["tonemap"] = r.tonemap;
        const scene::WhittedSettings& w = r.whitted;
        j["max_depth"] = w.max_depth;
        j["min_contribution"] = num(w.min_contribution);
        j["shadows"] = w.shadows;
        j["transmissive_shadows"] = w.transmissive_shadows;
        static const char* kFresnel[] = {"off", "schlick", "exact"};
        j["fresnel"] = kFresnel[int(w.fresnel)];
        j["adaptive"] = w.adaptive;
        j["adaptive_threshold"] = num(w.adaptive_threshold);
        j["adaptive_depth"] = w.adaptive_depth;
        j["area_light_samples"] = w.area_light_samples;
        j["glossy"] = w.glossy;
        j["aperture"] = num(w.aperture);
        if (w.focus_distance > 0) j["focus_distance"] = num(w.focus_distance);
        const scene::PathSettings& p = r.path;
        static const char* kFilters[] = {"box", "gaussian", "mitchell"};
        j["path"] = {{"max_depth", p.max_depth},
                     {"roulette_depth", p.roulette_depth},
                     {"sampler", p.sampler == scene::SamplerKind::kSobol ? "sobol" : "independent"},
                     {"filter", kFilters[int(p.filter)]},
                     {"filter_radius", num(p.filter_radius)},
                     {"time_limit", num(p.time_limit_s)}};
        const scene::PhotonSettings& ph = r.photon;
        j["photon"] = {{"photons", ph.photons},
                       {"caustic_photons", ph.caustic_photons},
                       {"k", ph.k},
                       {"gather_rays", ph.gather_rays},
                       {"max_depth", ph.max_depth}};
        const scene::SppmSettings& sp = r.sppm;
        j["sppm"] = {{"photons", sp.photons},
                     {"radius", num(sp.radius)},
                     {"alpha", num(sp.alpha)},
                     {"max_depth", sp.max_depth}};
        return j;
    }

    ojson fog() const {
        static const char* kModes[] = {"none", "linear", "exp", "exp2"};
        const scene::Fog& f = s_.fog;
        return {{"mode", kModes[int(f.mode)]}, {"color", vec(f.color)},
                {"density", num(f.density)},   {"start", num(f.start)},
                {"end", num(f.end)}};
    }

    ojson material(int i) const {
        const scene::Material& m = s_.materials[size_t(i)];
        const std::string what = "material \"" + m.name + "\"";
        if (m.base_color_texture >= 0 || m.metallic_roughness_texture >= 0 ||
            m.normal_texture >= 0 || m.emissive_texture >= 0 || m.transmission_texture >= 0)
            cannot(what + ": a glTF texture other than the diffuse one");
        if (!m.diffuse_uv.identity() || !m.base_color_uv.identity() ||
            !m.metallic_roughness_uv.identity() || !m.normal_uv.identity() ||
            !m.emissive_uv.identity() || !m.transmission_uv.identity())
            cannot(what + ": a texture transform (KHR_texture_transform)");
        if (m.anisotropy != 0) cannot(what + ": anisotropy");
        ojson j;
        j["name"] = names_[size_t(i)];
        j["ka"] = vec(m.ka);
        j["kd"] = vec(m.kd);
        j["ks"] = vec(m.ks);
        j["ke"] = vec(m.ke);
        j["emission_two_sided"] = m.emission_two_sided;
        j["shininess"] = num(m.shininess);
        j["alpha"] = num(m.alpha);
        j["kr"] = vec(m.kr);
        j["kt"] = vec(m.kt);
        j["ior"] = num(m.ior);
        j["illum"] = m.illum;
        j["fresnel"] = m.fresnel;
        j["two_sided"] = m.two_sided;
        if (m.back >= 0 && m.back < int(s_.materials.size())) j["back"] = names_[size_t(m.back)];
        j["cull_back_faces"] = m.cull_back_faces;
        if (m.has_checker) {
            j["checker"] = {{"colors", ojson::array({vec(m.checker.a), vec(m.checker.b)})},
                            {"scale", vec2(m.checker.scale)}};
        } else if (m.diffuse_texture >= 0) {
            if (!(s_.textures[size_t(m.diffuse_texture)].sampler == scene::TextureSampler{}))
                cannot(what + ": a texture sampler other than the default (glTF)");
            j["diffuse_texture"] = texture_path(m.diffuse_texture, what);
        }
        j["gloss"] = num(m.gloss);
        j["model"] = model_name(m.model);
        j["base_color"] = vec(m.base_color);
        j["metallic"] = num(m.metallic);
        j["roughness"] = num(m.roughness);
        j["eta"] = vec(m.eta);
        j["k"] = vec(m.k);
        j["transmission"] = num(m.transmission);
        if (!m.measured.empty()) j["measured"] = rel(m.measured);
        return j;
    }

    static ojson matrix(const Mat4& m) {
        ojson a = ojson::array();
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) a.push_back(num(m(r, c)));
        return ojson::array({{{"matrix", a}}});
    }

    ojson shape(const scene::Shape& sh, size_t index) {
        ojson j;
        if (sh.material < 0 || sh.material >= int(s_.materials.size()))
            cannot("shape " + std::to_string(index) + ": a material index out of range");
        switch (sh.type) {
            case scene::ShapeType::kMesh: {
                if (sh.mesh < 0 || sh.mesh >= int(s_.meshes.size()))
                    cannot("shape " + std::to_string(index) + ": a mesh index out of range");
                j["type"] = "mesh";
                j["file"] = mesh_file(sh.mesh);
                break;
            }
            case scene::ShapeType::kSphere:
                j["type"] = "sphere";
                j["center"] = vec(sh.center);
                j["radius"] = num(sh.radius);
                break;
            case scene::ShapeType::kQuad:
                j["type"] = "quad";
                j["center"] = vec(sh.center);
                j["u"] = vec(sh.u);
                j["v"] = vec(sh.v);
                break;
            case scene::ShapeType::kBox:
                j["type"] = "box";
                j["min"] = vec(sh.box_min);
                j["max"] = vec(sh.box_max);
                break;
            case scene::ShapeType::kQuadric: {
                static const char* kNames[] = {"cylinder", "cone", "paraboloid", "hyperboloid",
                                               "ellipsoid"};
                j["type"] = kNames[int(sh.quadric)];
                if (sh.quadric == scene::QuadricType::kEllipsoid) {
                    j["radii"] = vec(sh.radii);
                } else {
                    j["radius"] = num(sh.radius);
                    j["height"] = num(sh.height);
                    if (sh.quadric == scene::QuadricType::kHyperboloid) j["waist"] = num(sh.waist);
                }
                break;
            }
            case scene::ShapeType::kDisk:
                j["type"] = "disk";
                j["center"] = vec(sh.center);
                j["normal"] = vec(sh.normal);
                j["radius"] = num(sh.radius);
                j["inner_radius"] = num(sh.inner_radius);
                break;
            case scene::ShapeType::kPolygon: {
                j["type"] = "polygon";
                ojson v = ojson::array();
                for (const Vec3f& p : sh.points) v.push_back(vec(p));
                j["vertices"] = v;
                break;
            }
            case scene::ShapeType::kBezier: {
                j["type"] = "bezier";
                ojson patches = ojson::array();
                for (size_t p = 0; p + 15 < sh.points.size(); p += 16) {
                    ojson cp = ojson::array();
                    for (size_t k = 0; k < 16; ++k) cp.push_back(vec(sh.points[p + k]));
                    patches.push_back(cp);
                }
                j["patches"] = patches;
                break;
            }
        }
        j["material"] = names_[size_t(sh.material)];
        if (!(sh.world_from_object == Mat4::identity())) j["transform"] = matrix(sh.world_from_object);
        return j;
    }

    // Each mesh once, as <stem>.meshes/<index>.ply beside the scene file.
    std::string mesh_file(int mesh) {
        auto it = mesh_files_.find(mesh);
        if (it != mesh_files_.end()) return it->second;
        const scene::Mesh& m = s_.meshes[size_t(mesh)];
        if (!m.uvs1.empty() || !m.tangents.empty())
            warn(s_.source_path + ": mesh \"" + m.name +
                 "\": its second UV set and tangents are not written (PLY holds one UV set)");
        const std::string name = stem_ + ".meshes/" + std::to_string(mesh) + ".ply";
        out_.files.emplace_back(name, ply_bytes(m));
        mesh_files_[mesh] = name;
        return name;
    }

    ojson light(const scene::Light& l) const {
        ojson j;
        j["type"] = scene::light_type_name(l.type);
        j["ambient"] = vec(l.ambient);
        j["diffuse"] = vec(l.diffuse);
        j["specular"] = vec(l.specular);
        if (l.type != scene::LightType::kDirectional) {
            j["position"] = vec(l.position);
            j["attenuation"] = {{"constant", num(l.kc)}, {"linear", num(l.kl)},
                                {"quadratic", num(l.kq)}};
        }
        if (l.type == scene::LightType::kDirectional) j["direction"] = vec(l.direction);
        if (l.type == scene::LightType::kSpot) {
            j["direction"] = vec(l.spot_direction);
            j["cutoff"] = num(l.spot_cutoff_deg);
            j["exponent"] = num(l.spot_exponent);
        }
        if (l.type == scene::LightType::kArea) {
            j["u"] = vec(l.u);
            j["v"] = vec(l.v);
            j["emission"] = vec(l.emission);
            j["emission_two_sided"] = l.two_sided;
        }
        return j;
    }

    const scene::Scene& s_;
    fs::path dir_;
    std::string stem_;
    std::vector<std::string> names_;
    std::map<int, std::string> mesh_files_;
    JsonExport out_;
};

}  // namespace

JsonExport scene_to_json(const scene::Scene& scene, const std::string& json_path) {
    return Writer(scene, json_path).write();
}

}  // namespace candela::io
