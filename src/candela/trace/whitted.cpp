#include "candela/trace/whitted.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "candela/core/error.h"
#include "candela/core/progress.h"
#include "candela/film/tiles.h"
#include "candela/trace/camera.h"
#include "candela/trace/environment.h"
#include "candela/trace/local.h"
#include "candela/trace/optics.h"
#include "candela/trace/sampler.h"

namespace candela::trace {

namespace {

using film::kTile;

// What the random numbers at a ray-tree node are for (sampler.h's node_dimension).
enum RayTreeDimension : uint64_t { kGlossReflect = 1, kGlossRefract = 2, kAreaLight = 16 };

// A light where the shadow feelers go: world space.
struct ShadowLight {
    scene::LightType type = scene::LightType::kPoint;
    Vec3f position, direction;  // direction: the way a directional light travels
    Vec3f corner, u, v;         // area: the quad corner − u/2 − v/2 and its edges
    int shape = -1;             // area: its own quad, which never shadows it
};

struct Counters {
    int tree_depth = 0;  // levels of the ray tree: 1 = the primary ray hit something
    uint32_t cost = 0;   // traversal nodes + primitives over every ray of the tree
};

class WhittedTracer {
public:
    WhittedTracer(const scene::Scene& scene, const accel::Intersector& accel,
                  const LocalShading& ls, const scene::WhittedSettings& ws)
        : scene_(scene), accel_(accel), ls_(ls), ws_(ws) {
        for (const scene::Light& l : scene.lights) {
            ShadowLight s;
            s.type = l.type;
            s.position = l.position;
            s.direction = normalize(l.direction);
            s.u = l.u;
            s.v = l.v;
            s.corner = l.position - l.u * 0.5f - l.v * 0.5f;
            s.shape = l.type == scene::LightType::kArea ? l.shape : -1;
            lights_.push_back(s);
        }
        // Each shape's transmission for the shadow feelers: its material's kt, 0 without one.
        for (const scene::Shape& sh : scene.shapes)
            shape_kt_.push_back(sh.material >= 0 && sh.material < int(scene.materials.size())
                                    ? scene.materials[size_t(sh.material)].kt
                                    : Vec3f(0));
        // A structure that offers the one-pass feeler tests every primitive once (brute force).
        feeler_cost_ = uint32_t(accel.stats().primitives);
        emitter_.assign(scene.shapes.size(), false);
        for (const scene::Light& l : scene.lights)
            if (l.shape >= 0 && l.shape < int(emitter_.size())) emitter_[size_t(l.shape)] = true;
    }

    // The colour seen along `ray` at tree level `level` (0 = primary), whose contribution to the
    // pixel is at most `weight`; `node` names the ray-tree node for the sampler.
    Vec3f trace(const accel::Ray& ray, int level, Vec3f weight, const MediumStack& media,
                uint64_t node, const PixelSampler& rng, Counters* counters) const {
        accel::Hit hit;
        const bool found = accel_.intersect_surface(ray, &hit);
        return trace_hit(ray, found, hit, level, weight, media, node, rng, counters);
    }

    // trace() from the ray's intersection, found by the caller (intersect_surface's answer and
    // record): the primary rays of a pixel are intersected together.
    // `shadows`, where not null: the hit's shadow factors, light by light, as shadow() gives them
    // (primary_shadows).
    Vec3f trace_hit(const accel::Ray& ray, bool found, accel::Hit& hit, int level, Vec3f weight,
                    const MediumStack& media, uint64_t node, const PixelSampler& rng,
                    Counters* counters, const Vec3f* shadows = nullptr) const {
        counters->cost += hit.nodes_visited + hit.prims_tested;
        if (!found) return environment_radiance(scene_, ray.d);
        counters->tree_depth = std::max(counters->tree_depth, level + 1);

        const Vec3f d = normalize(ray.d);
        const SurfacePoint sp = surface_point(ls_, hit, d);
        if (textured(sp.material)) accel_.complete_hit(ray, &hit);  // uv for the texture
        const Vec3f local =
            finish_local(scene_, sp, hit.uv, shadowed_local(hit, sp, node, rng, counters, shadows));
        const bool on_light =
            hit.shape >= 0 && hit.shape < int(emitter_.size()) && emitter_[size_t(hit.shape)];
        const scene::Material* m = sp.material;
        if (on_light || !m || level >= ws_.max_depth) return local;
        const bool mirror = max_component(m->kr) > 0, clear = max_component(m->kt) > 0;
        if (!mirror && !clear) return local;

        // Normals on the side the ray comes from; the shading normal bends R and T, the
        // geometric one decides which side of the surface a new ray leaves from.
        const Vec3f ngf = dot(hit.ng, d) < 0 ? hit.ng : -hit.ng;
        const Vec3f nsf = dot(hit.ns, d) < 0 ? hit.ns : -hit.ns;
        const Vec3f wo = -d;  // optics.h: directions point away from the surface
        Vec3f r = reflect(wo, nsf);
        if (!(dot(r, ngf) > 0)) r = reflect(wo, ngf);

        Vec3f wr = m->kr, wt = m->kt;
        // The material's own Fresnel (MTL illum 5 and 7) where the scene's is off.
        const scene::Fresnel fresnel = ws_.fresnel != scene::Fresnel::kOff ? ws_.fresnel
                                       : m->fresnel                      ? scene::Fresnel::kExact
                                                                         : scene::Fresnel::kOff;
        if (!clear && m->fresnel) wr = fresnel_schlick_r0(-dot(nsf, d), m->kr);
        Vec3f t;
        MediumStack inner = media;
        if (clear) {
            // Entering or leaving: the geometric normal's own orientation (outward for closed
            // shapes, counter-clockwise front faces for meshes) against the ray.
            // A medium is named by its material, so that an object closed by several shapes (a
            // cylinder and its cap disks) is one medium.
            const bool entering = dot(hit.ng, d) < 0;
            const int medium = scene_.shapes[size_t(hit.shape)].material;
            float eta_i, eta_t;
            if (entering) {
                eta_i = media.current();
                eta_t = m->ior;
                inner.push(medium, m->ior);
            } else {
                eta_i = m->ior;
                inner.remove(medium);
                eta_t = inner.current();
            }
            bool ok = refract(wo, nsf, eta_i / eta_t, &t);
            if (ok && !(dot(t, ngf) < 0)) ok = refract(wo, ngf, eta_i / eta_t, &t);
            if (!ok) {
                wr = wr + wt;  // total internal reflection
                wt = Vec3f(0);
            } else if (fresnel != scene::Fresnel::kOff) {
                const float cos_i = -dot(nsf, d);
                const float f = fresnel == scene::Fresnel::kExact
                                    ? fresnel_exact(cos_i, eta_i, eta_t)
                                    : fresnel_schlick(cos_i, eta_i, eta_t);
                wr = wr + wt * f;
                wt = wt * (1 - f);
            }
        }

        Vec3f c = local;
        const bool glossy = ws_.glossy && m->gloss > 0;
        const Vec3f cw = weight * wr;
        if (max_component(wr) > 0 && max_component(cw) >= ws_.min_contribution) {
            Vec3f dir = glossy ? perturb(r, ngf, m->gloss,
                                         rng.uniform2(node_dimension(node, kGlossReflect)))
                               : r;
            const accel::Ray rr = accel::spawn_ray(hit.p, hit.ng, dir);
            c += wr * trace(rr, level + 1, cw, media, 2 * node, rng, counters);
        }
        const Vec3f tw = weight * wt;
        if (max_component(wt) > 0 && max_component(tw) >= ws_.min_contribution) {
            Vec3f dir = glossy ? perturb(t, -ngf, m->gloss,
                                         rng.uniform2(node_dimension(node, kGlossRefract)))
                               : t;
            const accel::Ray tr = accel::spawn_ray(hit.p, hit.ng, dir);
            c += wt * trace(tr, level + 1, tw, inner, 2 * node + 1, rng, counters);
        }
        return c;
    }

    // The most lights whose shadow factors primary_shadows takes for a packet.
    static constexpr size_t kPacketLights = 4;

    // The shadow factors of a packet's hits (bit k of `found`: hits[k] is one), out[i][k] for
    // light i: what shadow() gives each hit, its feelers taken as a packet by the intersector
    // (Intersector::transmittance_packet). False where that does not apply: shadows off, opaque
    // shadows, an area light of several samples, more than kPacketLights lights, or a structure
    // without packet feelers.
    // `rays` and `s`: room for kMaxPacket feelers and their factors (the caller's, so that they
    // are not constructed afresh for every pixel).
    bool primary_shadows(const accel::Hit* hits, uint32_t found, size_t n,
                         Vec3f (*out)[accel::Intersector::kMaxPacket], accel::Ray* rays,
                         Vec3f* s) const {
        if (!ws_.shadows || !ws_.transmissive_shadows || lights_.size() > kPacketLights)
            return false;
        for (const ShadowLight& L : lights_)
            if (L.type == scene::LightType::kArea && ws_.area_light_samples > 1) return false;
        size_t lane[accel::Intersector::kMaxPacket], m = 0;
        for (size_t k = 0; k < n; ++k)
            if (found >> k & 1) lane[m++] = k;
        if (m == 0) return true;
        for (size_t i = 0; i < lights_.size(); ++i) {
            const ShadowLight& L = lights_[i];
            for (size_t j = 0; j < m; ++j) {
                const accel::Hit& h = hits[lane[j]];
                rays[j] = L.type == scene::LightType::kDirectional
                              ? accel::spawn_ray(h.p, h.ng, -L.direction)
                              : accel::spawn_ray_to(h.p, h.ng, L.position);
            }
            if (!accel_.transmittance_packet({rays, m}, shape_kt_, L.shape, s)) return false;
            for (size_t j = 0; j < m; ++j) out[i][lane[j]] = s[j];
        }
        return true;
    }

private:
    // The local term: emission, ambient, and each light times its shadow factor; area lights
    // with n > 1 as n×n stratified point lights over the quad (Cook 1984's soft shadows).
    Vec3f shadowed_local(const accel::Hit& hit, const SurfacePoint& sp, uint64_t node,
                         const PixelSampler& rng, Counters* counters,
                         const Vec3f* shadows) const {
        if (!ws_.shadows) return local_unshadowed(ls_, sp);
        Vec3f c = shading::emission_and_ambient(ls_.model, *sp.gl);
        for (size_t i = 0; i < lights_.size(); ++i) {
            if (!(ls_.ambient[i].ambient == Vec3f(0)))
                c += shading::light_contribution(ls_.model, ls_.ambient[i], *sp.gl, sp.p, sp.n);
            const ShadowLight& L = lights_[i];
            const int n = L.type == scene::LightType::kArea ? ws_.area_light_samples : 1;
            if (n <= 1) {
                const Vec3f lc =
                    shading::light_contribution(ls_.model, ls_.lit[i], *sp.gl, sp.p, sp.n);
                if (max_component(lc) <= 0) continue;
                if (shadows) {
                    counters->cost += feeler_cost_;
                    c += lc * shadows[i];
                } else {
                    c += lc * shadow(hit, L, L.position, counters);
                }
                continue;
            }
            Vec3f sum;
            shading::GLLight g = ls_.lit[i];
            for (int k = 0; k < n * n; ++k) {
                const Vec2f j = rng.uniform2(node_dimension(node, kAreaLight + i * 4096 + k));
                const Vec2f ab = stratum_point(k, n, n, j);
                const Vec3f q = L.corner + L.u * ab.x + L.v * ab.y;
                g.position = Vec4f(transform_point(ls_.frame_from_world, q), 1.0f);
                const Vec3f lc = shading::light_contribution(ls_.model, g, *sp.gl, sp.p, sp.n);
                if (max_component(lc) <= 0) continue;
                sum += lc * shadow(hit, L, q, counters);
            }
            c += sum / float(n * n);
        }
        return c;
    }

    // S_i: 1 where the light at `target` is visible from the hit, 0 where it is blocked, and the
    // product of the kt of every transparent surface crossed in between (transmissive shadows).
    Vec3f shadow(const accel::Hit& hit, const ShadowLight& L, Vec3f target,
                 Counters* counters) const {
        const bool directional = L.type == scene::LightType::kDirectional;
        auto feeler = [&](Vec3f p, Vec3f ng) {
            return directional ? accel::spawn_ray(p, ng, -L.direction)
                               : accel::spawn_ray_to(p, ng, target);
        };
        accel::Ray ray = feeler(hit.p, hit.ng);
        if (!ws_.transmissive_shadows) return accel_.occluded(ray, ray.t_max) ? Vec3f(0) : Vec3f(1);
        Vec3f s(1);
        // In one pass where the structure can (the product of kt over the crossings is the same
        // in any order), else surface by surface, each feeler starting afresh on the far side;
        // either way one that crosses more than accel::kMaxFeelerCrossings surfaces is blocked.
        if (accel_.transmittance(ray, shape_kt_, L.shape, &s)) {
            counters->cost += feeler_cost_;
            return s;
        }
        for (int k = 0; k <= accel::kMaxFeelerCrossings; ++k) {
            accel::Hit h;
            const bool blocked = accel_.intersect_surface(ray, &h);
            counters->cost += h.nodes_visited + h.prims_tested;
            if (!blocked || (L.shape >= 0 && h.shape == L.shape)) return s;
            const int mi = h.shape >= 0 && h.shape < int(scene_.shapes.size())
                               ? scene_.shapes[size_t(h.shape)].material
                               : -1;
            if (mi < 0 || mi >= int(scene_.materials.size())) return Vec3f(0);
            s = s * scene_.materials[size_t(mi)].kt;
            if (!(max_component(s) > 0)) return Vec3f(0);
            ray = feeler(h.p, h.ng);
        }
        return Vec3f(0);
    }

    // A direction about `axis` from the Phong lobe cos^e (Cook 1984's glossy reflection), kept
    // on the side `side` points to (reflected back through the surface plane otherwise).
    static Vec3f perturb(Vec3f axis, Vec3f side, float e, Vec2f u) {
        const float cos_t = std::pow(u.x, 1.0f / (e + 1)), sin_t = std::sqrt(1 - cos_t * cos_t);
        const float phi = 2 * kPi * u.y;
        const Vec3f a = std::fabs(axis.x) < 0.9f ? Vec3f{1, 0, 0} : Vec3f{0, 1, 0};
        const Vec3f tx = normalize(cross(a, axis)), ty = cross(axis, tx);
        Vec3f w =
            normalize(tx * (sin_t * std::cos(phi)) + ty * (sin_t * std::sin(phi)) + axis * cos_t);
        if (!(dot(w, side) > 0)) w = w - side * (2 * dot(w, side));
        return w;
    }

    const scene::Scene& scene_;
    const accel::Intersector& accel_;
    const LocalShading& ls_;
    const scene::WhittedSettings& ws_;
    std::vector<ShadowLight> lights_;
    std::vector<Vec3f> shape_kt_;  // by shape id: the transmission of its material
    uint32_t feeler_cost_ = 0;     // what a one-pass feeler adds to Counters::cost
    std::vector<bool> emitter_;
};

// One frame of one view: the camera, the local shading in its eye space, the tracer and the
// sampling pattern, and the pixels rendered tile by tile.
class WhittedFrame {
public:
    WhittedFrame(const scene::Scene& scene, const accel::Intersector& accel, uint64_t seed,
                 const render::View& view, Aov aov, film::Film& film)
        : scene_(scene),
          ws_(scene.settings.whitted),
          accel_(accel),
          seed_(seed),
          w_(view.width),
          spp_(std::max(1, view.spp)),
          aov_(aov),
          camera_(view.camera, view.width, view.height),
          ls_(scene, camera_.eye_from_world()),
          tracer_(scene, accel, ls_, ws_),
          focus_(ws_.focus_distance > 0 ? ws_.focus_distance
                                        : length(view.camera.look_at - view.camera.position)),
          // A pinhole camera's primary rays of one pixel go to the intersector as a packet.
          packet_(!ws_.adaptive && !(ws_.aperture > 0) &&
                  size_t(spp_) <= accel::Intersector::kMaxPacket),
          nx_(std::max(1, int(std::sqrt(double(spp_))))),
          ny_((spp_ + nx_ - 1) / nx_),
          grid_(1 << ws_.adaptive_depth),
          lattice_w_(uint64_t(view.width) * grid_ + 1),
          film_(film),
          // The per-pixel counters only where an AOV shows them (at 1080p they would be 16 MB
          // filled by one thread before the parallel loop).
          cost_(aov == Aov::kCost ? size_t(view.width) * view.height : 0, 0),
          tree_(aov == Aov::kDepthTree ? size_t(view.width) * view.height : 0, 0) {}

    // The pixels of one tile (tiles run in parallel; each writes only its own pixels).
    void tile(const film::Tile& t);

    // The AOVs over the whole image, once every tile is done.
    void finish() {
        finish_image_aov(aov_, cost_, film_);
        if (aov_ == Aov::kDepthTree) {
            for (size_t i = 0; i < film_.rgb.size(); ++i)
                film_.rgb[i] = heat(float(tree_[i]) / float(ws_.max_depth + 1));
        }
    }

private:
    // The packets' rays, hits and shadow factors, made once per tile (a Hit and a Ray initialise
    // their members). A lazy record may leave a sphere hit's uv and derivatives as an earlier
    // pixel had them: they are read only after complete_hit.
    struct Packet {
        accel::Ray rays[accel::Intersector::kMaxPacket];
        accel::Hit hits[accel::Intersector::kMaxPacket];
        Vec3f shadows[WhittedTracer::kPacketLights][accel::Intersector::kMaxPacket];
        accel::Ray feelers[accel::Intersector::kMaxPacket];
        Vec3f factors[accel::Intersector::kMaxPacket];
        accel::Ray centre[kTile];
        accel::Hit centre_hit[kTile];
    };

    // One sample from its primary ray's intersection (intersect_surface's answer and record);
    // returns the colour with fog.
    Vec3f sample_hit(const accel::Ray& ray, bool found, accel::Hit& hit, const PixelSampler& rng,
                     Counters* counters, const Vec3f* shadows = nullptr) const {
        int depth_before = counters->tree_depth;
        counters->tree_depth = 0;
        Vec3f c = tracer_.trace_hit(ray, found, hit, 0, Vec3f(1), MediumStack{}, 1, rng,
                                    counters, shadows);
        // Fog by the eye-space depth of the primary hit (the caller's record).
        if (scene_.fog.mode != scene::Fog::Mode::kNone && found) {
            const Vec3f pe = transform_point(camera_.eye_from_world(), hit.p);
            c = apply_fog(scene_.fog, c, std::fabs(pe.z));
        }
        counters->tree_depth = std::max(depth_before, counters->tree_depth);
        return c;
    }

    // One sample: the ray through film position (fx, fy), with the sampler of its (pixel,
    // sample) key.
    Vec3f sample(float fx, float fy, const PixelSampler& rng, Vec2f lens, Counters* counters) const {
        const accel::Ray ray = camera_.lens_ray(fx, fy, lens, ws_.aperture, focus_);
        accel::Hit hit;
        const bool found = accel_.intersect_surface(ray, &hit);
        return sample_hit(ray, found, hit, rng, counters);
    }

    // Sample k's position in its pixel: the centre for one sample, else jittered in cell k of the
    // nx × ny strata.
    Vec2f jitter(int k, const PixelSampler& rng) const {
        if (spp_ <= 1) return Vec2f{0.5f, 0.5f};
        const Vec2f u = rng.uniform2(kDimPixel);
        return stratum_point(k, nx_, ny_, u);
    }

    // Adaptive supersampling: one ray per lattice point, keyed by its lattice position so that
    // tiles sharing an edge trace the very same rays.
    Vec3f lattice(int X, int Y, Counters* counters) const {
        const uint64_t key = uint64_t(Y) * lattice_w_ + uint64_t(X);
        const PixelSampler rng(seed_, key, 0);
        return sample(float(X) / float(grid_), float(Y) / float(grid_), rng,
                      rng.uniform2(kDimLens), counters);
    }

    // Whitted 1980, §4: the square with lattice corner (X, Y) and side s, corners c[4] (top-left,
    // top-right, bottom-left, bottom-right), split in four while they differ.
    Vec3f square(int X, int Y, int s, const Vec3f* c, Counters* counters) const {
        const Vec3f mean = (c[0] + c[1] + c[2] + c[3]) * 0.25f;
        float diff = 0;
        for (int k = 0; k < 4; ++k) {
            const Vec3f e = clamp01(c[k]) - clamp01(mean);
            diff = std::max(diff, std::max({std::fabs(e.x), std::fabs(e.y), std::fabs(e.z)}));
        }
        if (s == 1 || diff <= ws_.adaptive_threshold) return mean;
        const int hs = s / 2;
        const Vec3f top = lattice(X + hs, Y, counters), left = lattice(X, Y + hs, counters);
        const Vec3f mid = lattice(X + hs, Y + hs, counters);
        const Vec3f right = lattice(X + s, Y + hs, counters);
        const Vec3f bottom = lattice(X + hs, Y + s, counters);
        const Vec3f q0[4] = {c[0], top, left, mid}, q1[4] = {top, c[1], mid, right};
        const Vec3f q2[4] = {left, mid, c[2], bottom}, q3[4] = {mid, right, bottom, c[3]};
        return (square(X, Y, hs, q0, counters) + square(X + hs, Y, hs, q1, counters) +
                square(X, Y + hs, hs, q2, counters) + square(X + hs, Y + hs, hs, q3, counters)) *
               0.25f;
    }

    // Pixel (x, y) = i: the pixel's primary rays intersected together, then each traced on.
    Vec3f pixel_packet(int x, int y, size_t i, Packet& pk, Counters* counters) const {
        float fx[accel::Intersector::kMaxPacket], fy[accel::Intersector::kMaxPacket];
        for (int k = 0; k < spp_; ++k) {
            const Vec2f j = jitter(k, PixelSampler(seed_, i, uint64_t(k)));
            fx[k] = float(x) + j.x;
            fy[k] = float(y) + j.y;
        }
        accel::Ray* rays = pk.rays;
        camera_.rays(fx, fy, size_t(spp_), rays);
        accel::Hit* hits = pk.hits;
        const uint32_t found = accel_.intersect_surface_packet({rays, size_t(spp_)}, hits);
        // Their shadow feelers too, where the tracer can take them so.
        auto& shadows = pk.shadows;
        const bool packed =
            tracer_.primary_shadows(hits, found, size_t(spp_), shadows, pk.feelers, pk.factors);
        Vec3f c;
        for (int k = 0; k < spp_; ++k) {
            const PixelSampler rng(seed_, i, uint64_t(k));
            Vec3f s[WhittedTracer::kPacketLights];
            if (packed)
                for (size_t l = 0; l < scene_.lights.size(); ++l) s[l] = shadows[l][k];
            c += sample_hit(rays[k], found >> k & 1, hits[k], rng, counters, packed ? s : nullptr);
        }
        return c / float(spp_);
    }

    // Pixel (x, y) = i sample by sample (a thin lens, or more samples than a packet holds).
    Vec3f pixel_strata(int x, int y, size_t i, Counters* counters) const {
        Vec3f c;
        for (int k = 0; k < spp_; ++k) {
            const PixelSampler rng(seed_, i, uint64_t(k));
            const Vec2f j = jitter(k, rng);
            // The lens position only matters for a thin lens.
            const Vec2f lens = ws_.aperture > 0 ? rng.uniform2(kDimLens) : Vec2f{};
            c += sample(float(x) + j.x, float(y) + j.y, rng, lens, counters);
        }
        return c / float(spp_);
    }

    const scene::Scene& scene_;
    const scene::WhittedSettings& ws_;
    const accel::Intersector& accel_;
    uint64_t seed_;
    int w_, spp_;
    Aov aov_;
    CameraRays camera_;
    LocalShading ls_;
    WhittedTracer tracer_;
    float focus_;
    bool packet_;
    int nx_, ny_, grid_;
    uint64_t lattice_w_;
    film::Film& film_;
    std::vector<uint32_t> cost_;  // per pixel; each tile writes its own
    std::vector<int> tree_;
};

void WhittedFrame::tile(const film::Tile& t) {
    const int x0 = t.x0, y0 = t.y0, x1 = t.x1, y1 = t.y1;
    Packet pk;
    std::vector<Vec3f> corners;
    const int cw = x1 - x0 + 1;
    if (ws_.adaptive) {
        corners.resize(size_t(cw) * (y1 - y0 + 1));
        Counters scratch;
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x)
                corners[size_t(y - y0) * cw + (x - x0)] = lattice(x * grid_, y * grid_, &scratch);
    }
    for (int y = y0; y < y1; ++y) {
        // The row's centre rays (the film's depth and normal and the geometric AOVs),
        // intersected as one packet.
        static_assert(kTile <= int(accel::Intersector::kMaxPacket));
        float cx[kTile], cy[kTile];
        for (int x = x0; x < x1; ++x) {
            cx[x - x0] = float(x) + 0.5f;
            cy[x - x0] = float(y) + 0.5f;
        }
        accel::Ray* centre = pk.centre;
        camera_.rays(cx, cy, size_t(x1 - x0), centre);
        accel::Hit* centre_hit = pk.centre_hit;
        const uint32_t centre_found =
            accel_.intersect_surface_packet({centre, size_t(x1 - x0)}, centre_hit);
        for (int x = x0; x < x1; ++x) {
            const size_t i = size_t(y) * w_ + x;
            Counters counters;
            Vec3f c;
            if (ws_.adaptive) {
                const Vec3f* row0 = &corners[size_t(y - y0) * cw + (x - x0)];
                const Vec3f* row1 = row0 + cw;
                const Vec3f q[4] = {row0[0], row0[1], row1[0], row1[1]};
                c = square(x * grid_, y * grid_, grid_, q, &counters);
            } else if (packet_) {
                c = pixel_packet(x, y, i, pk, &counters);
            } else {
                c = pixel_strata(x, y, i, &counters);
            }
            film_.rgb[i] = c;
            if (!tree_.empty()) tree_[i] = counters.tree_depth;
            if (!cost_.empty()) cost_[i] = counters.cost;

            // The film's depth and normal and the geometric AOVs: the centre ray.
            if (!(centre_found >> (x - x0) & 1)) continue;
            const accel::Ray& ray = centre[x - x0];
            accel::Hit& hit = centre_hit[x - x0];
            if (aov_ == Aov::kUv) accel_.complete_hit(ray, &hit);
            film_.depth[i] = -transform_point(camera_.eye_from_world(), hit.p).z;
            film_.normal[i] = hit.ns;
            hit_aov(aov_, hit.ns, hit.uv, hit.shape, hit.primitive, &film_.rgb[i]);
        }
    }
}

class WhittedSession final : public render::Session {
public:
    WhittedSession(const scene::Scene& scene, const render::Settings& settings,
                   const WhittedOptions& options)
        : scene_(scene),
          settings_(render::resolve(scene, settings)),
          aov_(settings.aov != Aov::kNone ? settings.aov : options.aov),
          accel_(accel::make_intersector(settings.accel.value_or(options.accel),
                                         accel::build_geometry(scene))) {
        if (aov_ == Aov::kWireframe)
            throw Error("--aov wireframe: only the radiosity method shows its element mesh");
        if (aov_ == Aov::kPhotons)
            throw Error("--aov photons: only the photon method shows its photon maps");
    }

    int64_t work(const render::View& view, int) const override {
        return film::TileGrid(view.width, view.height).count();
    }

    void render(const render::View& view, int first, int, film::Frame& frame,
                Progress* progress) override {
        if (first != 0) return;  // one pass renders every sample
        film::Film& film = frame.start_image(view.width, view.height, scene_.background);
        WhittedFrame f(scene_, *accel_, settings_.seed, view, aov_, film);
        film::for_each_tile(view.width, view.height, [&](const film::Tile& t) {
            f.tile(t);
            if (progress) progress->advance();
        });
        if (cancelled()) return;  // the frame stays without samples
        f.finish();
        frame.samples = std::max(1, view.spp);
    }

private:
    const scene::Scene& scene_;
    scene::RenderSettings settings_;
    Aov aov_;
    std::unique_ptr<accel::Intersector> accel_;
};

}  // namespace

std::unique_ptr<render::Method> make_whitted_method() {
    return make_whitted_method(WhittedOptions{});
}

std::unique_ptr<render::Method> make_whitted_method(const WhittedOptions& options) {
    return std::make_unique<render::SessionMethod<WhittedSession, WhittedOptions>>(options);
}

}  // namespace candela::trace
