// Bicubic Bézier patches: the split into flat pieces, the ray–piece test, the hit record, bounds.
//
// The split is done once, when a structure is built: each patch is halved (de Casteljau at 1/2,
// in u or in v, whichever is more curved) until every piece is flat, so that the hierarchy bounds
// the surface tightly — a piece lies in the convex hull of its own control points, so their box
// is conservative — and so that Newton's method started from a piece's parameter centre converges
// in a few steps to the one root a flat piece can have.
//
// The test works in the ray's sheared frame, the watertight triangle test's (Woop et al. 2013): a
// linear map with the ray direction as its kernel, so the ray is the line x = y = 0 and z is the
// ray parameter t. The surface is projected there once, F(s, t) = (x, y) is solved by Newton from
// (1/2, 1/2), and the root is kept when it lies in the piece's domain up to its own uncertainty:
// the float rounding of F, carried into (s, t) by the inverse Jacobian. Neighbouring pieces and
// patches overlap by that uncertainty, so a ray through a shared edge or corner finds its root in
// at least one of them — the seam the old acceptance window (a fixed 1e-4 of sub-patch parameter,
// narrower than the rounding of the root at the sub-patch's scale) let rays through is closed.
// Where Newton does not settle (a grazing ray, a collapsed edge) the piece is subdivided in the
// ray frame and each quarter tried again: slower, as sure.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <vector>

#include "candela/accel/shapes.h"

namespace candela::accel {

namespace {

// De Casteljau at 1/2 of the cubic a[0..3] (stride `stride`) into lo and hi (exact halving: the
// shared middle point is one value in both halves).
template <class T>
void split_cubic(const T* a, int stride, T* lo, T* hi) {
    const T p0 = a[0], p1 = a[stride], p2 = a[2 * stride], p3 = a[3 * stride];
    const T p01 = (p0 + p1) * 0.5f, p12 = (p1 + p2) * 0.5f, p23 = (p2 + p3) * 0.5f;
    const T p012 = (p01 + p12) * 0.5f, p123 = (p12 + p23) * 0.5f;
    const T m = (p012 + p123) * 0.5f;
    lo[0] = p0;
    lo[stride] = p01;
    lo[2 * stride] = p012;
    lo[3 * stride] = m;
    hi[0] = m;
    hi[stride] = p123;
    hi[2 * stride] = p23;
    hi[3 * stride] = p3;
}

// The 4×4 net cp (cp[4r + c], c along u) halved in u (along each row) or in v (each column).
template <class T>
void split_net(const T* cp, bool in_u, T* lo, T* hi) {
    if (in_u) {
        for (int r = 0; r < 4; ++r) split_cubic(cp + 4 * r, 1, lo + 4 * r, hi + 4 * r);
    } else {
        for (int c = 0; c < 4; ++c) split_cubic(cp + c, 4, lo + c, hi + c);
    }
}

// How far the inner control points of the rows (along u) and of the columns (along v) stray from
// the chords of their ends: zero for a net that is linear in that direction.
void curvature(const Vec3f* cp, float* along_u, float* along_v) {
    float du = 0, dv = 0;
    for (int k = 0; k < 4; ++k) {
        for (int i = 1; i < 3; ++i) {
            const float f = float(i) / 3;
            du = std::max(du, length(cp[4 * k + i] - lerp(cp[4 * k], cp[4 * k + 3], f)));
            dv = std::max(dv, length(cp[4 * i + k] - lerp(cp[k], cp[12 + k], f)));
        }
    }
    *along_u = du;
    *along_v = dv;
}

// A piece is flat when its control points stray from the chords by at most this fraction of its
// size; kMaxSplits halvings bound the count (2^12 pieces per patch at the very most).
constexpr float kFlatness = 0.02f;
constexpr int kMaxSplits = 12;

// The piece's normal at its parameter centre and the sine of an angle past which no normal of
// the piece strays from it (sampled on a 9×9 grid, widened by half and by 3°): a ray whose
// direction makes a larger |cos| with the centre normal is tangent to the piece nowhere. And
// the box about the normal and the centre's ∂P/∂u that holds the control points.
void piece_frame(BezierPiece* piece) {
    Vec3f du, dv;
    bezier_eval(piece->cp, 0.5f, 0.5f, &du, &dv);
    Vec3f n = cross(du, dv);
    piece->graze = 1;  // tangent everywhere, as far as the test knows
    if (dot(n, n) > 0) {
        n = normalize(n);
        float cos_min = 1;
        for (int i = 0; i <= 8; ++i)
            for (int j = 0; j <= 8; ++j) {
                Vec3f a, b;
                bezier_eval(piece->cp, float(i) / 8, float(j) / 8, &a, &b);
                const Vec3f m = cross(a, b);
                if (dot(m, m) > 1e-12f * dot(n, n))
                    cos_min = std::min(cos_min, dot(normalize(m), n));
            }
        const float angle = 1.5f * std::acos(std::clamp(cos_min, -1.0f, 1.0f)) + 0.05f;
        piece->graze = angle >= 1.5707963f ? 1.0f : std::sin(angle);
    } else {
        n = {0, 0, 1};
    }
    Vec3f a = du - n * dot(du, n);
    if (!(dot(a, a) > 1e-12f * dot(du, du)) || !(dot(a, a) > 0))
        a = std::fabs(n.x) < 0.9f ? Vec3f{1, 0, 0} : Vec3f{0, 1, 0};
    a = normalize(a - n * dot(a, n));
    piece->axis[0] = a;
    piece->axis[1] = cross(n, a);
    piece->axis[2] = n;
    for (int k = 0; k < 3; ++k) {
        float lo = INFINITY, hi = -INFINITY, m = 0;
        for (const Vec3f& q : piece->cp) {
            const float d = dot(q, piece->axis[k]);
            lo = std::min(lo, d);
            hi = std::max(hi, d);
            m = std::max(m, std::fabs(d));
        }
        // The pad: the rounding of the halvings and of these dot products, and the overlap a
        // root accepted a little outside the piece may need.
        const float pad = 1e-4f * (hi - lo) + 64 * FLT_EPSILON * m;
        piece->lo[k] = lo - pad;
        piece->hi[k] = hi + pad;
    }
}

void split_piece(const BezierPiece& piece, int depth, std::vector<BezierPiece>* out) {
    float cu, cv;
    curvature(piece.cp, &cu, &cv);
    Bounds3f b;
    for (const Vec3f& q : piece.cp) b.extend(q);
    const float size = length(b.diagonal());
    if (depth >= kMaxSplits || !(std::max(cu, cv) > kFlatness * size)) {
        out->push_back(piece);
        piece_frame(&out->back());
        return;
    }
    const bool in_u = cu >= cv;
    BezierPiece lo = piece, hi = piece;
    split_net(piece.cp, in_u, lo.cp, hi.cp);
    if (in_u) {
        lo.u1 = hi.u0 = 0.5f * (piece.u0 + piece.u1);
    } else {
        lo.v1 = hi.v0 = 0.5f * (piece.v0 + piece.v1);
    }
    split_piece(lo, depth + 1, out);
    split_piece(hi, depth + 1, out);
}

// A net in the ray's sheared frame: x, y across the ray, z its parameter t.
struct RayNet {
    float x[16], y[16], z[16];
};

// Σ_r Σ_c B_c(s) B_r(t) n[4r + c] for x and y with both partial derivatives.
struct Eval {
    float x, y, xs, ys, xt, yt;
};
inline Eval eval_xy(const RayNet& n, float s, float t) {
    const scene::CubicBasis bs = scene::cubic_bernstein(s), bt = scene::cubic_bernstein(t);
    Eval e{0, 0, 0, 0, 0, 0};
    for (int r = 0; r < 4; ++r) {
        float x = 0, y = 0, xs = 0, ys = 0;
        for (int c = 0; c < 4; ++c) {
            x += n.x[4 * r + c] * bs.b[c];
            y += n.y[4 * r + c] * bs.b[c];
            xs += n.x[4 * r + c] * bs.d[c];
            ys += n.y[4 * r + c] * bs.d[c];
        }
        e.x += x * bt.b[r];
        e.y += y * bt.b[r];
        e.xs += xs * bt.b[r];
        e.ys += ys * bt.b[r];
        e.xt += x * bt.d[r];
        e.yt += y * bt.d[r];
    }
    return e;
}

inline float eval_z(const RayNet& n, float s, float t) {
    const scene::CubicBasis bs = scene::cubic_bernstein(s), bt = scene::cubic_bernstein(t);
    float z = 0;
    for (int r = 0; r < 4; ++r) {
        float zr = 0;
        for (int c = 0; c < 4; ++c) zr += n.z[4 * r + c] * bs.b[c];
        z += zr * bt.b[r];
    }
    return z;
}

enum class Newton { kHit, kCulled, kOutside, kUnsure };

// Newton on F(s, t) = (x, y) = 0 over the net from its parameter centre. kHit: a root in the
// net's domain (up to its uncertainty) with z in (z_min, z_max), written to *s, *t, *z. kCulled:
// the net's hull misses the ray or the interval, so there is no root. kOutside: Newton settled
// outside the domain (or beyond the interval), or left it far behind — no root where the ray
// meets the net once, as it does a flat net it is not tangent to. kUnsure: Newton did not
// settle. `noise` bounds the float rounding of F (the size of the numbers summed).
Newton newton(const RayNet& n, float z_min, float z_max, float noise, float* s_out, float* t_out,
              float* z_out) {
    float xlo = n.x[0], xhi = n.x[0], ylo = n.y[0], yhi = n.y[0], zlo = n.z[0], zhi = n.z[0];
    for (int i = 1; i < 16; ++i) {
        xlo = std::min(xlo, n.x[i]);
        xhi = std::max(xhi, n.x[i]);
        ylo = std::min(ylo, n.y[i]);
        yhi = std::max(yhi, n.y[i]);
        zlo = std::min(zlo, n.z[i]);
        zhi = std::max(zhi, n.z[i]);
    }
    const float extent = std::max(xhi - xlo, yhi - ylo);
    const float pad = 1e-4f * extent + 16 * noise;
    if (xlo > pad || xhi < -pad || ylo > pad || yhi < -pad) return Newton::kCulled;
    const float zpad = 1e-4f * (zhi - zlo) + 16 * noise;
    if (zhi < z_min - zpad || zlo > z_max + zpad) return Newton::kCulled;
    // Converged when F is within a millionth of the net's size of zero, or at the rounding floor.
    const float tol = 1e-6f * extent + 2 * noise;
    float s = 0.5f, t = 0.5f;
    for (int it = 0; it < 16; ++it) {
        const Eval e = eval_xy(n, s, t);
        const float det = e.xs * e.yt - e.xt * e.ys;
        if (std::fabs(e.x) <= tol && std::fabs(e.y) <= tol) {
            if (det == 0) return Newton::kUnsure;
            // The root's uncertainty in (s, t): the error of F (tolerance and rounding), through
            // the inverse Jacobian; plus a ten-thousandth of the domain, which covers neighbours
            // whose shared edge was rounded differently.
            const float err = (tol + 4 * noise) / std::fabs(det);
            const float ws = 1e-4f + err * (std::fabs(e.yt) + std::fabs(e.xt));
            const float wt = 1e-4f + err * (std::fabs(e.ys) + std::fabs(e.xs));
            // One more step from the values at hand: the root to the square of the residual,
            // which matters where the ray is near tangent (a lateral error δ is δ / tan θ in t).
            s -= (e.x * e.yt - e.y * e.xt) / det;
            t -= (e.xs * e.y - e.ys * e.x) / det;
            if (s < -ws || s > 1 + ws || t < -wt || t > 1 + wt) return Newton::kOutside;
            const float z = eval_z(n, s, t);
            if (!(z > z_min && z < z_max)) return Newton::kOutside;
            *s_out = s;
            *t_out = t;
            *z_out = z;
            return Newton::kHit;
        }
        if (!(det != 0) || !std::isfinite(det)) return Newton::kUnsure;
        s -= (e.x * e.yt - e.y * e.xt) / det;
        t -= (e.xs * e.y - e.ys * e.x) / det;
        // Far outside the domain: a flat piece has no root there the ray could also meet inside.
        if (!(std::fabs(s - 0.5f) < 1.5f) || !(std::fabs(t - 0.5f) < 1.5f)) return Newton::kOutside;
    }
    return Newton::kUnsure;
}

// The fallback, for rays near tangent to the piece (which may meet it twice, or Newton miss it):
// the net quartered in the ray frame, depth first, each quarter tried by Newton and quartered
// again unless its hull misses the ray or lies beyond the nearest hit so far, down to quarters a
// 64th of the piece's side.
constexpr int kMaxFallbackDepth = 6;

struct FallbackNode {
    RayNet net;
    float s0, s1, t0, t1;
    int depth;
};

bool subdivide(const RayNet& root, float z_min, float z_max, float noise, float* s_out,
               float* t_out, float* z_out) {
    FallbackNode stack[3 * kMaxFallbackDepth + 2];
    int top = 0;
    stack[top++] = {root, 0, 1, 0, 1, 0};
    bool found = false;
    while (top > 0) {
        const FallbackNode node = stack[--top];
        float s, t, z;
        const Newton r =
            node.depth == 0 ? Newton::kUnsure : newton(node.net, z_min, z_max, noise, &s, &t, &z);
        if (r == Newton::kHit) {
            *s_out = node.s0 + s * (node.s1 - node.s0);
            *t_out = node.t0 + t * (node.t1 - node.t0);
            *z_out = z_max = z;
            found = true;
        }
        // A hit narrows the interval; its quarter is still searched for a nearer root.
        if (r == Newton::kCulled || node.depth >= kMaxFallbackDepth) continue;
        // Four quarters: halve in s, then each half in t.
        RayNet lo, hi;
        FallbackNode kids[4];
        split_net(node.net.x, true, lo.x, hi.x);
        split_net(node.net.y, true, lo.y, hi.y);
        split_net(node.net.z, true, lo.z, hi.z);
        for (int h = 0; h < 2; ++h) {
            const RayNet& half = h == 0 ? lo : hi;
            FallbackNode& a = kids[2 * h];
            FallbackNode& b = kids[2 * h + 1];
            split_net(half.x, false, a.net.x, b.net.x);
            split_net(half.y, false, a.net.y, b.net.y);
            split_net(half.z, false, a.net.z, b.net.z);
            const float sm = 0.5f * (node.s0 + node.s1), tm = 0.5f * (node.t0 + node.t1);
            a.s0 = b.s0 = h == 0 ? node.s0 : sm;
            a.s1 = b.s1 = h == 0 ? sm : node.s1;
            a.t0 = node.t0;
            a.t1 = tm;
            b.t0 = tm;
            b.t1 = node.t1;
            a.depth = b.depth = node.depth + 1;
        }
        for (const FallbackNode& k : kids) stack[top++] = k;
    }
    return found;
}

}  // namespace

void split_bezier_patch(const BezierPatch& patch, uint32_t index, std::vector<BezierPiece>* out) {
    BezierPiece whole;
    std::copy(patch.cp, patch.cp + 16, whole.cp);
    whole.patch = index;
    split_piece(whole, 0, out);
}

bool intersect_bezier(const BezierPiece& piece, const Ray& ray, const WatertightRay& r, float t_min,
                      float t_max, float* t, float* u_out, float* v_out) {
    if (!std::isfinite(r.sz) || !std::isfinite(r.sx) || !std::isfinite(r.sy)) return false;
    // The piece's oriented box first: a few dot products where the projection below takes 48.
    float t0 = t_min, t1 = t_max;
    for (int k = 0; k < 3; ++k) {
        const float on = dot(ray.o, piece.axis[k]), dn = dot(ray.d, piece.axis[k]);
        const float e =
            4 * FLT_EPSILON * (std::fabs(on) + std::fabs(piece.lo[k]) + std::fabs(piece.hi[k]));
        const float lo = piece.lo[k] - e - on, hi = piece.hi[k] + e - on;
        if (dn == 0) {
            if (lo > 0 || hi < 0) return false;
            continue;
        }
        float a = lo / dn, b = hi / dn;
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a * (1 - 4 * FLT_EPSILON));
        t1 = std::min(t1, b * (1 + 4 * FLT_EPSILON));
        if (!(t0 <= t1)) return false;
    }
    RayNet n;
    float scale = 0;
    for (int i = 0; i < 16; ++i) {
        const Vec3f q = piece.cp[i] - r.o;
        n.x[i] = q[r.kx] - r.sx * q[r.kz];
        n.y[i] = q[r.ky] - r.sy * q[r.kz];
        n.z[i] = r.sz * q[r.kz];
        scale = std::max(scale, std::max(std::fabs(q[r.kx]), std::fabs(q[r.ky])));
        scale = std::max(scale, std::fabs(q[r.kz]));
    }
    // x = q_x − s_x·q_z with |s_x| ≤ 1, summed with weights that add to one: a few roundings of
    // numbers no larger than `scale`, and those of q = cp − o (cp itself and o).
    const float noise = 8 * FLT_EPSILON * scale;
    float s, tt, z;
    Newton res = newton(n, t_min, t_max, noise, &s, &tt, &z);
    if (res == Newton::kCulled) return false;
    // Newton's answer is final where the ray is steeper to the piece than any of its tangent
    // planes: it meets the piece at most once. Nearer the tangent it may meet it twice (Newton
    // finding the far root) or Newton may have missed the root: subdivide.
    const float c = dot(ray.d, piece.axis[2]);
    if (c * c < piece.graze * piece.graze * dot(ray.d, ray.d)) {
        if (!subdivide(n, t_min, t_max, noise, &s, &tt, &z)) return false;
    } else if (res == Newton::kOutside) {
        return false;
    } else if (res == Newton::kHit) {
        // Newton's root stands.
    } else if (!subdivide(n, t_min, t_max, noise, &s, &tt, &z)) {
        return false;
    }
    // A root a little outside the piece is on the patch all the same (its neighbour's); one a
    // little outside the patch is moved onto its edge.
    *u_out = std::clamp(piece.u0 + s * (piece.u1 - piece.u0), 0.0f, 1.0f);
    *v_out = std::clamp(piece.v0 + tt * (piece.v1 - piece.v0), 0.0f, 1.0f);
    *t = z;
    return true;
}

void surface_bezier(const BezierPatch& patch, float u, float v, Hit* hit) {
    Vec3f du, dv;
    hit->p = bezier_eval(patch.cp, u, v, &du, &dv);
    Vec3f n = cross(du, dv);
    // Degenerate at collapsed edges (the teapot's lid and bottom centres): take the derivatives
    // a little inside the domain, where the surface is regular.
    if (dot(n, n) < 1e-20f * std::max(dot(du, du) + dot(dv, dv), 1e-30f) || dot(n, n) == 0) {
        float uu = std::clamp(u, 1e-3f, 1 - 1e-3f), vv = std::clamp(v, 1e-3f, 1 - 1e-3f);
        Vec3f du2, dv2;
        bezier_eval(patch.cp, uu, vv, &du2, &dv2);
        n = cross(du2, dv2);
        if (dot(du, du) == 0) du = du2;
        if (dot(dv, dv) == 0) dv = dv2;
    }
    hit->ng = normalize(n);
    hit->ns = hit->ng;
    hit->uv = {u, v};
    hit->dpdu = du;
    hit->dpdv = dv;
}

Bounds3f bounds_of(const BezierPiece& p) {
    Bounds3f b;
    for (const Vec3f& q : p.cp) b.extend(q);
    // The convex hull holds the piece exactly; the pad covers the rounding of the halvings that
    // made its control points and of the Newton root accepted a little outside its domain.
    const Vec3f e = b.diagonal();
    const float m = std::max({std::fabs(b.lo.x), std::fabs(b.lo.y), std::fabs(b.lo.z),
                              std::fabs(b.hi.x), std::fabs(b.hi.y), std::fabs(b.hi.z)});
    const float pad = 1e-4f * max_component(e) + 64 * FLT_EPSILON * m;
    b.lo = b.lo - Vec3f(pad);
    b.hi = b.hi + Vec3f(pad);
    return b;
}

}  // namespace candela::accel
