// The BVH traversal for one node width, included by bvh.cpp once per width inside its own
// namespace: CANDELA_BVH_WIDTH 4 (SSE2, the x86-64 baseline) and 8 (AVX2, compiled under
// `#pragma GCC target("avx2")` and picked at run time). Not a header: it has no include guard
// and relies on bvh.cpp's includes and on TreeView, Triangle4 and PrimitiveSet.
//
// One ray against the W child boxes of a node at once (slab test with per-ray near/far plane
// selection; far distances scaled by 1 + 2γ₃, Ize, "Robust BVH Ray Traversal", JCGT 2013, with
// boxes padded outwards by a few ulps at build time), the hit children prefetched, visited front
// to back from a stack whose popped entries are culled against the best hit; any-hit queries
// (occluded) take leaf children first (at width 8), otherwise node order, and stop at the first
// hit, as Embree's traverseAnyHit. Leaves test four triangles at once with the watertight test
// (Woop, Benthin & Wald, JCGT 2013) in SSE, falling back to the scalar test (which decides in
// double) when an edge function is exactly zero. Every float operation is the same IEEE operation
// at either width (no fused multiply-add), so both widths find the same hits.

constexpr int kWidth = CANDELA_BVH_WIDTH;
using Node = bvh::Node<kWidth>;

#if CANDELA_BVH_WIDTH == 8
using VFloat = __m256;
inline VFloat vbroadcast(float x) { return _mm256_set1_ps(x); }
inline VFloat vload(const float* p) { return _mm256_load_ps(p); }
inline VFloat vzero() { return _mm256_setzero_ps(); }
inline VFloat vadd(VFloat a, VFloat b) { return _mm256_add_ps(a, b); }
inline VFloat vsub(VFloat a, VFloat b) { return _mm256_sub_ps(a, b); }
inline VFloat vmul(VFloat a, VFloat b) { return _mm256_mul_ps(a, b); }
inline VFloat vmin(VFloat a, VFloat b) { return _mm256_min_ps(a, b); }
inline VFloat vmax(VFloat a, VFloat b) { return _mm256_max_ps(a, b); }
inline VFloat vand(VFloat a, VFloat b) { return _mm256_and_ps(a, b); }
inline VFloat vandnot(VFloat a, VFloat b) { return _mm256_andnot_ps(a, b); }
inline VFloat vor(VFloat a, VFloat b) { return _mm256_or_ps(a, b); }
inline VFloat vxor(VFloat a, VFloat b) { return _mm256_xor_ps(a, b); }
// The predicates of SSE's cmpeqps, cmpltps, cmpleps (and cmpltps with the operands swapped
// for >), so that both widths decide alike, NaNs included.
inline VFloat veq(VFloat a, VFloat b) { return _mm256_cmp_ps(a, b, _CMP_EQ_OQ); }
inline VFloat vlt(VFloat a, VFloat b) { return _mm256_cmp_ps(a, b, _CMP_LT_OS); }
inline VFloat vgt(VFloat a, VFloat b) { return _mm256_cmp_ps(a, b, _CMP_GT_OS); }
inline int vmask(VFloat a) { return _mm256_movemask_ps(a); }
inline int vle_mask(VFloat a, VFloat b) { return vmask(_mm256_cmp_ps(a, b, _CMP_LE_OS)); }
inline void vstore(float* p, VFloat a) { _mm256_store_ps(p, a); }
#else
using VFloat = __m128;
inline VFloat vbroadcast(float x) { return _mm_set1_ps(x); }
inline VFloat vload(const float* p) { return _mm_load_ps(p); }
inline VFloat vzero() { return _mm_setzero_ps(); }
inline VFloat vadd(VFloat a, VFloat b) { return _mm_add_ps(a, b); }
inline VFloat vsub(VFloat a, VFloat b) { return _mm_sub_ps(a, b); }
inline VFloat vmul(VFloat a, VFloat b) { return _mm_mul_ps(a, b); }
inline VFloat vmin(VFloat a, VFloat b) { return _mm_min_ps(a, b); }
inline VFloat vmax(VFloat a, VFloat b) { return _mm_max_ps(a, b); }
inline VFloat vand(VFloat a, VFloat b) { return _mm_and_ps(a, b); }
inline VFloat vandnot(VFloat a, VFloat b) { return _mm_andnot_ps(a, b); }
inline VFloat vor(VFloat a, VFloat b) { return _mm_or_ps(a, b); }
inline VFloat vxor(VFloat a, VFloat b) { return _mm_xor_ps(a, b); }
inline VFloat veq(VFloat a, VFloat b) { return _mm_cmpeq_ps(a, b); }
inline VFloat vlt(VFloat a, VFloat b) { return _mm_cmplt_ps(a, b); }
inline VFloat vgt(VFloat a, VFloat b) { return _mm_cmpgt_ps(a, b); }
inline int vmask(VFloat a) { return _mm_movemask_ps(a); }
inline int vle_mask(VFloat a, VFloat b) { return vmask(_mm_cmple_ps(a, b)); }
inline void vstore(float* p, VFloat a) { _mm_store_ps(p, a); }
#endif

// A leaf's triangles are tested kWidth at a time: one Triangle4 block per pass at width 4, two
// consecutive blocks per pass at width 8 (a leaf is up to kMaxLeaf / 4 blocks).
constexpr int kBlocksPerPass = kWidth / 4;

// The row of v[9][4] at `p` in the pass's first block, over the pass's blocks: at width 8 block
// 0 in lanes 0–3 and block 1 (or, for a one-block pass — a leaf's odd last block — block 0
// again, so that every lane holds one of the pass's triangles) in lanes 4–7.
inline VFloat load_row(const char* p, bool two) {
#if CANDELA_BVH_WIDTH == 8
    const __m128 lo = _mm_load_ps(reinterpret_cast<const float*>(p));
    return _mm256_insertf128_ps(
        _mm256_castps128_ps256(lo),
        two ? _mm_load_ps(reinterpret_cast<const float*>(p + sizeof(Triangle4))) : lo, 1);
#else
    (void)two;
    return _mm_load_ps(reinterpret_cast<const float*>(p));
#endif
}

// Ize 2013: with the slab distances computed in float, scaling the far distance by 1 + 2γ₃
// makes the box test conservative.
constexpr float kRobustFar = 1.0f + 2.0f * (3 * 0x1p-24f) / (1 - 3 * 0x1p-24f);
// The deepest tree: kMaxSahDepth binned levels, then object medians (≤ 32 more levels).
// (+ kWidth: the ordering of three or more children at width 8 writes one entry past those it
// pushes.)
constexpr int kStackSize = (kWidth - 1) * (kMaxSahDepth + 33) + 1 + kWidth;

#if CANDELA_BVH_WIDTH == 8
// Lane i (< 4) of v in every lane.
inline __m256 lane(__m128 v, int i) {
    return _mm256_permutevar8x32_ps(_mm256_castps128_ps256(v), _mm256_set1_epi32(i));
}

// The watertight test's axes for each outcome of the comparisons ax > ay (bit 0), ay > az
// (bit 1), ax > az (bit 2) and the signs d < 0 (bits 3-5): WatertightRay's kz = ax > ay ? (ax > az
// ? 0 : 2) : (ay > az ? 1 : 2), kx and ky the next two axes cyclically, swapped where d[kz] < 0;
// as a vpermilps order (kx, ky, kz, kz) and as the byte offsets of their rows in a Triangle4.
struct Axes {
    alignas(16) int32_t order[4];
    int32_t row[4];
};
struct AxesTable {
    Axes v[64];
    constexpr AxesTable() : v() {
        for (int i = 0; i < 64; ++i) {
            const bool xy = i & 1, yz = i >> 1 & 1, xz = i >> 2 & 1;
            const int z = xy ? (xz ? 0 : 2) : (yz ? 1 : 2);
            int x = z == 2 ? 0 : z + 1;
            int y = x == 2 ? 0 : x + 1;
            if (i >> (3 + z) & 1) {
                const int t = x;
                x = y;
                y = t;
            }
            const int kRows = int(offsetof(Triangle4, v));
            v[i] = {{x, y, z, z}, {kRows + 16 * x, kRows + 16 * y, kRows + 16 * z, 0}};
        }
    }
};
constexpr AxesTable kAxes;
#endif  // (the 4-wide setup chooses its axes in scalars)

struct TraversalRay {
    // ix, iy, iz: 1/d for the near planes; jx, jy, jz: 1/d scaled by kRobustFar for the far
    // planes (Ize's scaling of the far distance moved into the reciprocal: the same number of
    // roundings, so the same bound, and one multiplication fewer on the path from a node's load
    // to its children's).
    VFloat ox, oy, oz, ix, iy, iz, jx, jy, jz;
    // Byte offsets in a node of the bounds rows of the near and far planes on each axis.
    // (Pointer-sized, so that an offset and a constant fold into one addressing mode.)
    intptr_t near_x, near_y, near_z, far_x, far_y, far_z;
    // Watertight triangle test (see shapes.h), broadcast to the lanes of a leaf pass; row_x,
    // row_y, row_z: the byte offsets in a Triangle4 of the first vertex's rows kx, ky, kz (the
    // others' are 48 and 96 bytes further).
    intptr_t row_x, row_y, row_z;
    VFloat sx, sy, sz, okx, oky, okz;

    // The reciprocals and the watertight test's axes and shear (the values WatertightRay
    // computes, by the same comparisons and divisions), without branches — the dominant axis
    // and the signs of an incoherent ray are coin tosses — and with each group of divisions in
    // one vector division (the same IEEE quotients).
    __attribute__((always_inline)) explicit TraversalRay(const Ray& r) {
#if CANDELA_BVH_WIDTH == 8
        // In vectors: d and o loaded whole, the axes from one table lookup on the comparisons
        // and signs, d[kx], d[ky], d[kz] and o[kx], o[ky], o[kz] by one permutation each.
        constexpr float kTiny = 1e-20f;
        const __m128 zero = _mm_setzero_ps(), minus0 = _mm_set1_ps(-0.0f);
        // (d, 0) and (o, d.x): the 16 bytes from each (a Ray goes on past d with t_min).
        static_assert(offsetof(Ray, o) + 16 <= sizeof(Ray) && offsetof(Ray, d) + 16 <= sizeof(Ray));
        const __m128 dv = _mm_blend_ps(_mm_loadu_ps(&r.d.x), zero, 0b1000);
        const __m128 ov = _mm_loadu_ps(&r.o.x);
        const __m128 sign = _mm_and_ps(dv, minus0);
        const __m128 abs = _mm_andnot_ps(minus0, dv);
        const __m128 tiny = _mm_cmplt_ps(abs, _mm_set1_ps(kTiny));
        const __m128 safe = _mm_blendv_ps(dv, _mm_or_ps(sign, _mm_set1_ps(kTiny)), tiny);
        const __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), safe);
        const __m128 far = _mm_mul_ps(inv, _mm_set1_ps(kRobustFar));
        ox = lane(ov, 0);
        oy = lane(ov, 1);
        oz = lane(ov, 2);
        ix = lane(inv, 0);
        iy = lane(inv, 1);
        iz = lane(inv, 2);
        jx = lane(far, 0);
        jy = lane(far, 1);
        jz = lane(far, 2);
        set_plane_rows(_mm_movemask_ps(dv));
        // Lanes ax > ay, ay > az and ax > az; and d < 0 (not the sign bit: -0 is not < 0).
        const int gt = _mm_movemask_ps(
            _mm_cmpgt_ps(_mm_shuffle_ps(abs, abs, _MM_SHUFFLE(3, 0, 1, 0)),
                         _mm_shuffle_ps(abs, abs, _MM_SHUFFLE(3, 2, 2, 1))));
        const int negative = _mm_movemask_ps(_mm_cmplt_ps(dv, zero)) & 7;
        const Axes& k = kAxes.v[(gt & 7) | negative << 3];
        row_x = k.row[0];
        row_y = k.row[1];
        row_z = k.row[2];
        const __m128i order = _mm_load_si128(reinterpret_cast<const __m128i*>(k.order));
        const __m128 dk = _mm_permutevar_ps(dv, order);  // d[kx], d[ky], d[kz], d[kz]
        const __m128 ok = _mm_permutevar_ps(ov, order);
        const __m128 shear = _mm_div_ps(_mm_blend_ps(dk, _mm_set1_ps(1.0f), 0b1100),
                                        _mm_shuffle_ps(dk, dk, _MM_SHUFFLE(2, 2, 2, 2)));
        sx = lane(shear, 0);
        sy = lane(shear, 1);
        sz = lane(shear, 2);
        okx = lane(ok, 0);
        oky = lane(ok, 1);
        okz = lane(ok, 2);
#else
        const float d[3] = {r.d.x, r.d.y, r.d.z};
        constexpr float kTiny = 1e-20f;
        const __m128 dv = _mm_set_ps(0.0f, r.d.z, r.d.y, r.d.x);
        const __m128 sign = _mm_and_ps(dv, _mm_set1_ps(-0.0f));
        const __m128 tiny = _mm_cmplt_ps(_mm_andnot_ps(_mm_set1_ps(-0.0f), dv), _mm_set1_ps(kTiny));
        const __m128 safe = _mm_or_ps(_mm_andnot_ps(tiny, dv),
                                      _mm_and_ps(tiny, _mm_or_ps(sign, _mm_set1_ps(kTiny))));
        alignas(16) float inv[4];
        _mm_store_ps(inv, _mm_div_ps(_mm_set1_ps(1.0f), safe));
        ox = vbroadcast(r.o.x);
        oy = vbroadcast(r.o.y);
        oz = vbroadcast(r.o.z);
        ix = vbroadcast(inv[0]);
        iy = vbroadcast(inv[1]);
        iz = vbroadcast(inv[2]);
        jx = vbroadcast(inv[0] * kRobustFar);
        jy = vbroadcast(inv[1] * kRobustFar);
        jz = vbroadcast(inv[2] * kRobustFar);
        set_plane_rows(_mm_movemask_ps(dv));
        const float ax = std::fabs(r.d.x), ay = std::fabs(r.d.y), az = std::fabs(r.d.z);
        // WatertightRay's choice, ax > ay ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2), the next
        // two axes cyclically, swapped where d[kz] < 0 — as arithmetic, which the compiler
        // does not turn back into branches.
        const int xy = ax > ay, xz = ax > az, yz = ay > az;
        const int z = 2 - 2 * (xy & xz) - ((xy ^ 1) & yz);
        constexpr int kNext[3] = {1, 2, 0};
        const int x0 = kNext[z], y0 = kNext[x0];
        const int flip = -int(d[z] < 0);
        const int kx = x0 ^ ((x0 ^ y0) & flip);
        const int ky = y0 ^ ((x0 ^ y0) & flip);
        const int kz = z;
        constexpr int kRows = int(offsetof(Triangle4, v));
        row_x = kRows + 16 * kx;
        row_y = kRows + 16 * ky;
        row_z = kRows + 16 * kz;
        alignas(16) float shear[4];
        _mm_store_ps(shear, _mm_div_ps(_mm_set_ps(1.0f, 1.0f, d[ky], d[kx]), _mm_set1_ps(d[kz])));
        sx = vbroadcast(shear[0]);
        sy = vbroadcast(shear[1]);
        sz = vbroadcast(shear[2]);
        const float o[3] = {r.o.x, r.o.y, r.o.z};
        okx = vbroadcast(o[kx]);
        oky = vbroadcast(o[ky]);
        okz = vbroadcast(o[kz]);
#endif
    }

private:
    // near_x … far_z from the sign bits of d (bit a: std::signbit(d[a]), as movmskps gives
    // them): a negative direction enters a box through its upper bound.
    void set_plane_rows(int signs) {
        constexpr int kRow = int(sizeof(float)) * kWidth;  // one row of Node::bounds
        near_x = (signs & 1) * kRow;
        near_y = (2 + (signs >> 1 & 1)) * kRow;
        near_z = (4 + (signs >> 2 & 1)) * kRow;
        far_x = near_x ^ kRow;
        far_y = near_y ^ kRow;
        far_z = near_z ^ kRow;
    }
};

inline int box_mask(const Node& n, const TraversalRay& r, VFloat t_min, VFloat t_max,
                    VFloat* t_near) {
    const char* b = reinterpret_cast<const char*>(n.bounds);
    auto row = [b](intptr_t offset) { return vload(reinterpret_cast<const float*>(b + offset)); };
    const VFloat nx = vmul(vsub(row(r.near_x), r.ox), r.ix);
    const VFloat ny = vmul(vsub(row(r.near_y), r.oy), r.iy);
    const VFloat nz = vmul(vsub(row(r.near_z), r.oz), r.iz);
    const VFloat fx = vmul(vsub(row(r.far_x), r.ox), r.jx);
    const VFloat fy = vmul(vsub(row(r.far_y), r.oy), r.jy);
    const VFloat fz = vmul(vsub(row(r.far_z), r.oz), r.jz);
    const VFloat tn = vmax(vmax(nx, ny), vmax(nz, t_min));
    const VFloat tf = vmin(vmin(fx, fy), vmin(fz, t_max));
    *t_near = tn;
    return vle_mask(tn, tf);
}

inline int ctz(unsigned m) { return __builtin_ctz(m); }

#if CANDELA_BVH_WIDTH == 8
// For each 8-bit mask, the indices of its set bits in ascending order, three bits each.
struct PackTable {
    uint32_t v[256];
    constexpr PackTable() : v() {
        for (unsigned m = 0; m < 256; ++m) {
            uint32_t packed = 0;
            int k = 0;
            for (unsigned c = 0; c < 8; ++c)
                if (m >> c & 1) packed |= c << (3 * k++);
            v[m] = packed;
        }
    }
};
constexpr PackTable kPackTable;

// The vpermd index that moves the lanes set in `mask` (< 256) to the front, in order.
inline __m256i pack_index(unsigned mask) {
    const __m256i shifts = _mm256_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21);
    return _mm256_srlv_epi32(_mm256_set1_epi32(int(kPackTable.v[mask])), shifts);
}
#endif

// The scalar watertight ray, made only where a traversal needs it: for the exact-zero fallback
// and for primitives other than triangles (rare on meshes).
class LazyWatertightRay {
public:
    explicit LazyWatertightRay(const Ray& ray) : ray_(ray) {}
    const WatertightRay& get() {
        if (!made_) {
            new (storage_) WatertightRay(ray_);
            made_ = true;
        }
        return *std::launder(reinterpret_cast<const WatertightRay*>(storage_));
    }

private:
    const Ray& ray_;
    bool made_ = false;
    alignas(WatertightRay) unsigned char storage_[sizeof(WatertightRay)];
};

// kWidth watertight tests at once over the blocks of one pass (`used`: the lanes holding
// triangles). Returns the mask of used lanes hit in (t_min, t_best) and T, det, V, W per lane;
// *fallback is set when an edge function is exactly zero in a used lane (the caller then decides
// those triangles with the scalar test, which resolves it in double). kAny: the mask only.
template <bool kAny>
inline int triangle_mask(const Triangle4* blk, bool two, int used, const TraversalRay& r,
                         float t_min, float t_best, float* T_out, float* det_out, float* V_out,
                         float* W_out, bool* fallback) {
    // The first vertex's rows kx, ky, kz; each next vertex's 48 bytes further (constant
    // displacements of one addressing mode).
    constexpr int kVertex = 3 * 16;
    const char* px = reinterpret_cast<const char*>(blk) + r.row_x;
    const char* py = reinterpret_cast<const char*>(blk) + r.row_y;
    const char* pz = reinterpret_cast<const char*>(blk) + r.row_z;
    const VFloat a_x = vsub(load_row(px, two), r.okx);
    const VFloat a_y = vsub(load_row(py, two), r.oky);
    const VFloat a_z = vsub(load_row(pz, two), r.okz);
    const VFloat b_x = vsub(load_row(px + kVertex, two), r.okx);
    const VFloat b_y = vsub(load_row(py + kVertex, two), r.oky);
    const VFloat b_z = vsub(load_row(pz + kVertex, two), r.okz);
    const VFloat c_x = vsub(load_row(px + 2 * kVertex, two), r.okx);
    const VFloat c_y = vsub(load_row(py + 2 * kVertex, two), r.oky);
    const VFloat c_z = vsub(load_row(pz + 2 * kVertex, two), r.okz);
    const VFloat ax = vsub(a_x, vmul(r.sx, a_z));
    const VFloat ay = vsub(a_y, vmul(r.sy, a_z));
    const VFloat bx = vsub(b_x, vmul(r.sx, b_z));
    const VFloat by = vsub(b_y, vmul(r.sy, b_z));
    const VFloat cx = vsub(c_x, vmul(r.sx, c_z));
    const VFloat cy = vsub(c_y, vmul(r.sy, c_z));
    const VFloat U = vsub(vmul(cx, by), vmul(cy, bx));
    const VFloat V = vsub(vmul(ax, cy), vmul(ay, cx));
    const VFloat W = vsub(vmul(bx, ay), vmul(by, ax));
    const VFloat zero = vzero();
    const int zero_mask = vmask(vor(vor(veq(U, zero), veq(V, zero)), veq(W, zero))) & used;
    // Where U, V and W of a used lane are nonzero, "some negative and some positive" (a miss) is
    // "their sign bits differ": the sign bit of (U ^ V) | (U ^ W). Only sign bits are read from
    // here on (vmask), and a lane with a NaN fails the t tests below either way (its det and T
    // are NaN). Nearest-hit passes missing every triangle by these signs alone return before
    // det and T (not any-hit's: there the branch mispredicts more than it saves).
    const VFloat mixed = vor(vxor(U, V), vxor(U, W));
    if (!kAny && ((~vmask(mixed) & used) | zero_mask) == 0) return 0;
    if (zero_mask) {
        *fallback = true;
        return 0;
    }
    const VFloat det = vadd(vadd(U, V), W);
    const VFloat az = vmul(r.sz, a_z);
    const VFloat bz = vmul(r.sz, b_z);
    const VFloat cz = vmul(r.sz, c_z);
    const VFloat T = vadd(vadd(vmul(U, az), vmul(V, bz)), vmul(W, cz));
    const VFloat sign = vand(det, vbroadcast(-0.0f));
    const VFloat ts = vxor(T, sign);
    const VFloat da = vxor(det, sign);
    // (No det ≠ 0 test: three nonzero terms of one sign cannot sum to zero.)
    VFloat ok = vandnot(mixed, vgt(ts, vmul(vbroadcast(t_min), da)));
    ok = vand(ok, vlt(ts, vmul(vbroadcast(t_best), da)));
    const int mask = vmask(ok) & used;
    if (!kAny && mask) {
        vstore(T_out, T);
        vstore(det_out, det);
        vstore(V_out, V);
        vstore(W_out, W);
    }
    return mask;
}

// The triangles of one pass (one block, or two at width 8) over (t_min, best->t); updates *best
// (nearest hit) and returns whether anything was hit. kAny: stops at the first hit, *best is
// then only meaningful as "hit", and best->t is the ray's t_max, passed as t_max (not reloaded
// through the pointer each pass).
template <bool kAny>
bool test_pass(const Triangle4* blk, bool two, const TraversalRay& tr, LazyWatertightRay& wr,
               float t_min, float t_max, PrimHit* best) {
    // Every lane holds one of the pass's triangles (a block's unused lanes repeat its lane 0, a
    // one-block pass repeats the block in lanes 4–7), so any lane may be tested: a hit in a
    // repeated lane is also one in the lane it repeats. The nearest hit takes the lowest lane of
    // equal t, so never a repeat, and at width 8 only the lanes of the blocks in the pass.
    const int used = kWidth == 8 && !two && !kAny ? 0x0F : (1 << kWidth) - 1;
    alignas(32) float T[kWidth], det[kWidth], V[kWidth], W[kWidth];
    bool fallback = false;
    unsigned mask =
        unsigned(triangle_mask<kAny>(blk, two, used, tr, t_min, kAny ? t_max : best->t, T, det, V,
                                     W, &fallback));
    if (fallback) {
        bool any = false;
        for (int k = 0; k < (two ? 2 : 1); ++k) {
            const Triangle4& b = blk[k];
            for (uint32_t l = 0; l < b.tri_count; ++l) {
                Vec3f v0{b.v[0][l], b.v[1][l], b.v[2][l]};
                Vec3f v1{b.v[3][l], b.v[4][l], b.v[5][l]};
                Vec3f v2{b.v[6][l], b.v[7][l], b.v[8][l]};
                float t, b1, b2;
                if (intersect_triangle(wr.get(), v0, v1, v2, t_min, best->t, &t, &b1, &b2)) {
                    *best = {t, b.prim[l], b1, b2, &b.v[0][0], l};
                    if (kAny) return true;
                    any = true;
                }
            }
        }
        return any;
    }
    if (mask == 0) return false;
    if (kAny) return true;
    // The nearest of the lanes hit (the lowest lane on a tie, as the scalar loop would).
    while (mask) {
        const int l = ctz(mask);
        mask &= mask - 1;
        const float inv = 1.0f / det[l];
        const float t = T[l] * inv;
        if (t < best->t) {
            const Triangle4& b = blk[l >> 2];
            *best = {t, b.prim[l & 3], V[l] * inv, W[l] * inv, &b.v[0][0], uint32_t(l & 3)};
        }
    }
    return true;
}

// One cache line towards L1. Inline assembly because GCC 12 dropped every _mm_prefetch (and
// __builtin_prefetch) of this file: the binaries held no prefetch instruction at all, so the
// "prefetched" children of earlier versions never were.
inline void prefetch_line(const void* p) {
    asm volatile("prefetcht0 %0" : : "m"(*static_cast<const char*>(p)));
}

inline void prefetch_block(const Triangle4* b) {
    const char* p = reinterpret_cast<const char*>(b);
    prefetch_line(p);
    prefetch_line(p + 64);
    prefetch_line(p + 128);
}

inline void prefetch_child(const TreeView<kWidth>& tree, const Node& n, int c) {
    const int32_t ref = n.child[c];
    if (ref >= 0) {
        const char* p = reinterpret_cast<const char*>(&tree.nodes[ref]);
        for (size_t o = 0; o < sizeof(Node); o += 64) prefetch_line(p + o);
    } else {
        prefetch_block(&tree.blocks[~ref]);
        if (n.blocks[c] > 1) prefetch_block(&tree.blocks[~ref + 1]);
    }
}

// Returns whether anything was hit; for kAny stops at the first hit.
template <bool kAny>
bool traverse(const TreeView<kWidth>& tree, const Ray& ray, PrimHit* best,
              uint32_t* nodes_visited, uint32_t* prims_tested) {
    if (tree.root == bvh::kEmpty) return false;
    LazyWatertightRay wr(ray);
    const TraversalRay tr(ray);
    const float t_min = ray.t_min;
    const VFloat t_min_v = vbroadcast(t_min);
    struct Entry {
        int32_t ref;
        float t;
    };
    // Any-hit: best->t stays the ray's t_max until the first hit, which ends the search, so its
    // stack holds references only and nothing popped is culled.
    Entry stack[kAny ? 1 : kStackSize];
    int32_t rstack[kAny ? kStackSize + kWidth : 1];  // + kWidth: the vector stores' tails
    int sp = 0;
    const float t_max = best->t;
    const VFloat t_max_v = vbroadcast(t_max);
    int32_t ref = tree.root;
    bool any = false;
    uint32_t visited = 0, tested = 0;
    for (;;) {
        bool pop = false;
        if (ref >= 0) {
            const Node& n = tree.nodes[ref];
            // Any-hit (no children prefetched): the line of child[] requested with the bounds'
            // lines, not only once the box test is done.
            if (kAny) prefetch_line(n.child);
            if (!kAny) ++visited;  // (occluded() reports no cost)
            VFloat tn;
            unsigned mask =
                unsigned(box_mask(n, tr, t_min_v, kAny ? t_max_v : vbroadcast(best->t), &tn));
            if (mask == 0) {
                pop = true;
            } else {
                // Fetch every child that will be visited now: incoherent rays are bound by
                // memory latency, and this overlaps the children's misses. Not for any-hit
                // queries, which stop at their first hit before visiting most of what they would
                // fetch (bunny shadow rays 3-4 % faster without, the 1M mesh's no slower).
                if (!kAny)
                    for (unsigned m = mask; m; m &= m - 1) prefetch_child(tree, n, ctz(m));
                alignas(32) float d[kWidth];
                if (!kAny) vstore(d, tn);
                const int i0 = ctz(mask);
                mask &= mask - 1;
                if (mask == 0) {
                    ref = n.child[i0];
                    continue;
                }
#if CANDELA_BVH_WIDTH == 8
                if (kAny) {
                    // Leaves first (a leaf can end the search, a node only leads to more), in
                    // node order otherwise: the inner children pushed, then the leaves, and the
                    // search goes on with the last of them — without a branch on how many were
                    // hit: the one to go on with picked directly (the highest leaf hit, else the
                    // highest inner child), the others packed by a table permutation and stored
                    // in two vector stores that nothing reads soon.
                    // (A leaf's reference is negative: the sign bits of child[] mark them.)
                    const unsigned all = mask | (1u << i0);
                    const __m256i refs =
                        _mm256_load_si256(reinterpret_cast<const __m256i*>(n.child));
                    unsigned leaves = all & unsigned(_mm256_movemask_ps(_mm256_castsi256_ps(refs)));
                    unsigned inner = all & ~leaves;
                    const int top = 31 - __builtin_clz(leaves ? leaves : inner);
                    ref = n.child[top];
                    leaves &= ~(1u << top);
                    inner &= ~(1u << top);
                    _mm256_storeu_si256(reinterpret_cast<__m256i*>(rstack + sp),
                                        _mm256_permutevar8x32_epi32(refs, pack_index(inner)));
                    sp += __builtin_popcount(inner);
                    _mm256_storeu_si256(reinterpret_cast<__m256i*>(rstack + sp),
                                        _mm256_permutevar8x32_epi32(refs, pack_index(leaves)));
                    sp += __builtin_popcount(leaves);
                    continue;
                }
#endif
                if (kAny) {
#if CANDELA_BVH_WIDTH != 8
                    // Any hit ends the search, so order does not pay (Embree's traverseAnyHit):
                    // go on with the first, push the others.
                    ref = n.child[i0];
                    for (; mask; mask &= mask - 1) rstack[sp++] = n.child[ctz(mask)];
                    continue;
#endif
                }
                const int i1 = ctz(mask);
                mask &= mask - 1;
#if CANDELA_BVH_WIDTH == 8
                if (mask == 0) {
                    // Two hit children ordered without a branch (it mispredicts on half the
                    // incoherent rays' nodes), the distances taken from the register, not the
                    // stored d[]: the farther pushed (i0 first where d[i0] <= d[i1]).
                    const VFloat v0 = _mm256_permutevar8x32_ps(tn, _mm256_set1_epi32(i0));
                    const VFloat v1 = _mm256_permutevar8x32_ps(tn, _mm256_set1_epi32(i1));
                    const int swap = vmask(_mm256_cmp_ps(v0, v1, _CMP_NLE_US)) & 1;
                    const int nearc = i0 ^ ((i0 ^ i1) & -swap);
                    const int farc = i0 ^ i1 ^ nearc;
                    stack[sp++] = {n.child[farc], d[farc]};
                    ref = n.child[nearc];
                    continue;
                }
#endif
                if (mask == 0) {
                    if (d[i0] <= d[i1]) {
                        stack[sp++] = {n.child[i1], d[i1]};
                        ref = n.child[i0];
                    } else {
                        stack[sp++] = {n.child[i0], d[i0]};
                        ref = n.child[i1];
                    }
                    continue;
                }
                // Three or more: push in order far to near, continue with the nearest.
#if CANDELA_BVH_WIDTH == 8
                // Each child's place in that order computed at once, without branches (an
                // insertion sort mispredicts on every incoherent ray): the children farther than
                // it, and those as far with a lower index — the order of a stable sort by
                // descending distance, as the insertion sort below.
                {
                    const unsigned hit = mask | (1u << i0) | (1u << i1);
                    const int k = __builtin_popcount(hit);
                    for (unsigned m = hit; m; m &= m - 1) {
                        const int c = ctz(m);
                        const VFloat dc = vbroadcast(d[c]);
                        const unsigned before = unsigned(vmask(vgt(tn, dc))) |
                                                (unsigned(vmask(veq(tn, dc))) & ((1u << c) - 1));
                        stack[sp + __builtin_popcount(before & hit)] = {n.child[c], d[c]};
                    }
                    sp += k - 1;
                    ref = stack[sp].ref;  // the nearest, written one past the pushed entries
                    continue;
                }
#endif
                int idx[kWidth] = {i0, i1};
                int k = 2;
                while (mask) {
                    idx[k++] = ctz(mask);
                    mask &= mask - 1;
                }
                for (int i = 1; i < k; ++i)
                    for (int j = i; j > 0 && d[idx[j]] > d[idx[j - 1]]; --j)
                        std::swap(idx[j], idx[j - 1]);
                for (int i = 0; i < k - 1; ++i) stack[sp++] = {n.child[idx[i]], d[idx[i]]};
                ref = n.child[idx[k - 1]];
                continue;
            }
        } else {
            // The leaf's triangles, a pass per block (width 4) or per two blocks (width 8), then
            // the other primitives, listed from its first block.
            const Triangle4* first = &tree.blocks[~ref];
            bool hit = false;
            for (const Triangle4* bp = first;;) {
                const bool two = kBlocksPerPass == 2 && bp->more;
                const Triangle4* last = two ? bp + 1 : bp;
                if (bp->tri_count) {
                    if (!kAny) tested += bp->tri_count + (two ? last->tri_count : 0);
                    if (test_pass<kAny>(bp, two, tr, wr, t_min, t_max, best)) {
                        hit = true;
                        if (kAny) break;
                    }
                }
                if (!last->more) break;
                bp = last + 1;
            }
            if (!(kAny && hit)) {
                for (uint32_t i = 0; i < first->other_count; ++i) {
                    if (!kAny) ++tested;
                    if (tree.prims->intersect(tree.others[first->other_first + i], ray,
                                              wr.get(), t_min, best)) {
                        hit = true;
                        if (kAny) break;
                    }
                }
            }
            any = any || hit;
            if (kAny && hit) break;
            pop = true;
        }
        if (pop && kAny) {
            if (sp == 0) break;
            ref = rstack[--sp];
        } else if (pop) {
            bool found = false;
            while (sp > 0) {
                const Entry& e = stack[--sp];
                if (e.t <= best->t) {
                    ref = e.ref;
                    found = true;
                    break;
                }
            }
            if (!found) break;
        }
    }
    *nodes_visited = visited;
    *prims_tested = tested;
    return any;
}
