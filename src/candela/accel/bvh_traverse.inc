// The BVH traversal for one node width, included by bvh.cpp once per width inside its own
// namespace: CANDELA_BVH_WIDTH 4 (SSE2, the x86-64 baseline) and 8 (AVX2, compiled under
// `#pragma GCC target("avx2")` and picked at run time). Not a header: it has no include guard
// and relies on bvh.cpp's includes and on TreeView, Triangle4 and PrimitiveSet.
//
// One ray against the W child boxes of a node at once (slab test with per-ray near/far plane
// selection; far distances scaled by 1 + 2γ₃, Ize, "Robust BVH Ray Traversal", JCGT 2013, with
// boxes padded outwards by a few ulps at build time), the hit children prefetched, visited front
// to back from a stack whose popped entries are culled against the best hit; any-hit queries
// (occluded) take the children in node order and stop at the first hit, as Embree's
// traverseAnyHit. Leaves test four triangles at once with the watertight test (Woop, Benthin &
// Wald, JCGT 2013) in SSE, falling back to the scalar test (which decides in double) when an
// edge function is exactly zero. Every float operation is the same IEEE operation at either
// width (no fused multiply-add), so both widths find the same hits.

constexpr int kWidth = CANDELA_BVH_WIDTH;
using Node = bvh::Node<kWidth>;

#if CANDELA_BVH_WIDTH == 8
using VFloat = __m256;
inline VFloat vbroadcast(float x) { return _mm256_set1_ps(x); }
inline VFloat vload(const float* p) { return _mm256_load_ps(p); }
inline VFloat vsub(VFloat a, VFloat b) { return _mm256_sub_ps(a, b); }
inline VFloat vmul(VFloat a, VFloat b) { return _mm256_mul_ps(a, b); }
inline VFloat vmin(VFloat a, VFloat b) { return _mm256_min_ps(a, b); }
inline VFloat vmax(VFloat a, VFloat b) { return _mm256_max_ps(a, b); }
// _CMP_LE_OS is the predicate of SSE's cmpleps, so both widths decide alike.
inline int vle_mask(VFloat a, VFloat b) { return _mm256_movemask_ps(_mm256_cmp_ps(a, b, _CMP_LE_OS)); }
inline void vstore(float* p, VFloat a) { _mm256_store_ps(p, a); }
#else
using VFloat = __m128;
inline VFloat vbroadcast(float x) { return _mm_set1_ps(x); }
inline VFloat vload(const float* p) { return _mm_load_ps(p); }
inline VFloat vsub(VFloat a, VFloat b) { return _mm_sub_ps(a, b); }
inline VFloat vmul(VFloat a, VFloat b) { return _mm_mul_ps(a, b); }
inline VFloat vmin(VFloat a, VFloat b) { return _mm_min_ps(a, b); }
inline VFloat vmax(VFloat a, VFloat b) { return _mm_max_ps(a, b); }
inline int vle_mask(VFloat a, VFloat b) { return _mm_movemask_ps(_mm_cmple_ps(a, b)); }
inline void vstore(float* p, VFloat a) { _mm_store_ps(p, a); }
#endif

// Ize 2013: with the slab distances computed in float, scaling the far distance by 1 + 2γ₃
// makes the box test conservative.
constexpr float kRobustFar = 1.0f + 2.0f * (3 * 0x1p-24f) / (1 - 3 * 0x1p-24f);
// The deepest tree: kMaxSahDepth binned levels, then object medians (≤ 32 more levels).
constexpr int kStackSize = (kWidth - 1) * (kMaxSahDepth + 33) + 1;

struct TraversalRay {
    VFloat ox, oy, oz, ix, iy, iz;
    int near_x, near_y, near_z, far_x, far_y, far_z;
    // Watertight triangle test (see shapes.h), broadcast to the four triangles of a block.
    int kx, ky, kz;
    __m128 sx, sy, sz, okx, oky, okz;

    TraversalRay(const Ray& r, const WatertightRay& w) {
        auto inv = [](float d) {
            constexpr float kTiny = 1e-20f;
            return 1.0f / (std::fabs(d) < kTiny ? std::copysign(kTiny, d) : d);
        };
        ox = vbroadcast(r.o.x);
        oy = vbroadcast(r.o.y);
        oz = vbroadcast(r.o.z);
        ix = vbroadcast(inv(r.d.x));
        iy = vbroadcast(inv(r.d.y));
        iz = vbroadcast(inv(r.d.z));
        near_x = std::signbit(r.d.x) ? 1 : 0;
        near_y = std::signbit(r.d.y) ? 3 : 2;
        near_z = std::signbit(r.d.z) ? 5 : 4;
        far_x = near_x ^ 1;
        far_y = near_y ^ 1;
        far_z = near_z ^ 1;
        kx = w.kx;
        ky = w.ky;
        kz = w.kz;
        sx = _mm_set1_ps(w.sx);
        sy = _mm_set1_ps(w.sy);
        sz = _mm_set1_ps(w.sz);
        okx = _mm_set1_ps(r.o[kx]);
        oky = _mm_set1_ps(r.o[ky]);
        okz = _mm_set1_ps(r.o[kz]);
    }
};

inline int box_mask(const Node& n, const TraversalRay& r, VFloat t_min, VFloat t_max,
                    VFloat* t_near) {
    const VFloat nx = vmul(vsub(vload(n.bounds[r.near_x]), r.ox), r.ix);
    const VFloat ny = vmul(vsub(vload(n.bounds[r.near_y]), r.oy), r.iy);
    const VFloat nz = vmul(vsub(vload(n.bounds[r.near_z]), r.oz), r.iz);
    const VFloat fx = vmul(vsub(vload(n.bounds[r.far_x]), r.ox), r.ix);
    const VFloat fy = vmul(vsub(vload(n.bounds[r.far_y]), r.oy), r.iy);
    const VFloat fz = vmul(vsub(vload(n.bounds[r.far_z]), r.oz), r.iz);
    const VFloat tn = vmax(vmax(nx, ny), vmax(nz, t_min));
    const VFloat tf = vmin(vmul(vmin(vmin(fx, fy), fz), vbroadcast(kRobustFar)), t_max);
    *t_near = tn;
    return vle_mask(tn, tf);
}

inline int ctz(unsigned m) { return __builtin_ctz(m); }

// Four watertight tests at once. Returns the mask of lanes hit in (t_min, t_best) and T, det,
// V, W per lane; *fallback is set when an edge function is exactly zero in a used lane (the
// caller then decides that block with the scalar test, which resolves it in double).
inline int triangle4_mask(const Triangle4& b, const TraversalRay& r, float t_min, float t_best,
                          float* T_out, float* det_out, float* V_out, float* W_out,
                          bool* fallback) {
    const int kx = r.kx, ky = r.ky, kz = r.kz;
    const __m128 a_x = _mm_sub_ps(_mm_load_ps(b.v[kx]), r.okx);
    const __m128 a_y = _mm_sub_ps(_mm_load_ps(b.v[ky]), r.oky);
    const __m128 a_z = _mm_sub_ps(_mm_load_ps(b.v[kz]), r.okz);
    const __m128 b_x = _mm_sub_ps(_mm_load_ps(b.v[3 + kx]), r.okx);
    const __m128 b_y = _mm_sub_ps(_mm_load_ps(b.v[3 + ky]), r.oky);
    const __m128 b_z = _mm_sub_ps(_mm_load_ps(b.v[3 + kz]), r.okz);
    const __m128 c_x = _mm_sub_ps(_mm_load_ps(b.v[6 + kx]), r.okx);
    const __m128 c_y = _mm_sub_ps(_mm_load_ps(b.v[6 + ky]), r.oky);
    const __m128 c_z = _mm_sub_ps(_mm_load_ps(b.v[6 + kz]), r.okz);
    const __m128 ax = _mm_sub_ps(a_x, _mm_mul_ps(r.sx, a_z));
    const __m128 ay = _mm_sub_ps(a_y, _mm_mul_ps(r.sy, a_z));
    const __m128 bx = _mm_sub_ps(b_x, _mm_mul_ps(r.sx, b_z));
    const __m128 by = _mm_sub_ps(b_y, _mm_mul_ps(r.sy, b_z));
    const __m128 cx = _mm_sub_ps(c_x, _mm_mul_ps(r.sx, c_z));
    const __m128 cy = _mm_sub_ps(c_y, _mm_mul_ps(r.sy, c_z));
    const __m128 U = _mm_sub_ps(_mm_mul_ps(cx, by), _mm_mul_ps(cy, bx));
    const __m128 V = _mm_sub_ps(_mm_mul_ps(ax, cy), _mm_mul_ps(ay, cx));
    const __m128 W = _mm_sub_ps(_mm_mul_ps(bx, ay), _mm_mul_ps(by, ax));
    const __m128 zero = _mm_setzero_ps();
    const int used = (1 << b.tri_count) - 1;
    const __m128 any_zero =
        _mm_or_ps(_mm_or_ps(_mm_cmpeq_ps(U, zero), _mm_cmpeq_ps(V, zero)), _mm_cmpeq_ps(W, zero));
    if (_mm_movemask_ps(any_zero) & used) {
        *fallback = true;
        return 0;
    }
    const __m128 neg =
        _mm_or_ps(_mm_or_ps(_mm_cmplt_ps(U, zero), _mm_cmplt_ps(V, zero)), _mm_cmplt_ps(W, zero));
    const __m128 pos =
        _mm_or_ps(_mm_or_ps(_mm_cmpgt_ps(U, zero), _mm_cmpgt_ps(V, zero)), _mm_cmpgt_ps(W, zero));
    const __m128 det = _mm_add_ps(_mm_add_ps(U, V), W);
    const __m128 az = _mm_mul_ps(r.sz, a_z);
    const __m128 bz = _mm_mul_ps(r.sz, b_z);
    const __m128 cz = _mm_mul_ps(r.sz, c_z);
    const __m128 T = _mm_add_ps(_mm_add_ps(_mm_mul_ps(U, az), _mm_mul_ps(V, bz)), _mm_mul_ps(W, cz));
    const __m128 sign = _mm_and_ps(det, _mm_set1_ps(-0.0f));
    const __m128 ts = _mm_xor_ps(T, sign);
    const __m128 da = _mm_xor_ps(det, sign);
    __m128 ok = _mm_andnot_ps(_mm_and_ps(neg, pos), _mm_cmpneq_ps(det, zero));
    ok = _mm_and_ps(ok, _mm_cmpgt_ps(ts, _mm_mul_ps(_mm_set1_ps(t_min), da)));
    ok = _mm_and_ps(ok, _mm_cmplt_ps(ts, _mm_mul_ps(_mm_set1_ps(t_best), da)));
    const int mask = _mm_movemask_ps(ok) & used;
    if (mask) {
        _mm_store_ps(T_out, T);
        _mm_store_ps(det_out, det);
        _mm_store_ps(V_out, V);
        _mm_store_ps(W_out, W);
    }
    return mask;
}

inline void prefetch_block(const Triangle4* b) {
    const char* p = reinterpret_cast<const char*>(b);
    _mm_prefetch(p, _MM_HINT_T0);
    _mm_prefetch(p + 64, _MM_HINT_T0);
    _mm_prefetch(p + 128, _MM_HINT_T0);
}

inline void prefetch_child(const TreeView<kWidth>& tree, const Node& n, int c) {
    const int32_t ref = n.child[c];
    if (ref >= 0) {
        const char* p = reinterpret_cast<const char*>(&tree.nodes[ref]);
        for (size_t o = 0; o < sizeof(Node); o += 64) _mm_prefetch(p + o, _MM_HINT_T0);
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
    const WatertightRay wr(ray);
    const TraversalRay tr(ray, wr);
    const float t_min = ray.t_min;
    const VFloat t_min_v = vbroadcast(t_min);
    struct Entry {
        int32_t ref;
        float t;
    };
    Entry stack[kStackSize];
    int sp = 0;
    int32_t ref = tree.root;
    bool any = false;
    uint32_t visited = 0, tested = 0;
    for (;;) {
        bool pop = false;
        if (ref >= 0) {
            const Node& n = tree.nodes[ref];
            ++visited;
            VFloat tn;
            unsigned mask = unsigned(box_mask(n, tr, t_min_v, vbroadcast(best->t), &tn));
            if (mask == 0) {
                pop = true;
            } else {
                // Fetch every child that will be visited now: incoherent rays are bound by
                // memory latency, and this overlaps the children's misses.
                for (unsigned m = mask; m; m &= m - 1) prefetch_child(tree, n, ctz(m));
                alignas(32) float d[kWidth];
                vstore(d, tn);
                const int i0 = ctz(mask);
                mask &= mask - 1;
                if (mask == 0) {
                    ref = n.child[i0];
                    continue;
                }
                if (kAny) {
                    // Any hit ends the search, so order does not pay (Embree's traverseAnyHit):
                    // go on with the first, push the others.
                    ref = n.child[i0];
                    for (; mask; mask &= mask - 1) {
                        const int c = ctz(mask);
                        stack[sp++] = {n.child[c], d[c]};
                    }
                    continue;
                }
                const int i1 = ctz(mask);
                mask &= mask - 1;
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
            bool done = false;
            for (const Triangle4* bp = &tree.blocks[~ref];; ++bp) {
                const Triangle4& b = *bp;
                if (b.tri_count) {
                    tested += b.tri_count;
                    alignas(16) float T[4], det[4], V[4], W[4];
                    bool fallback = false;
                    unsigned mask =
                        unsigned(triangle4_mask(b, tr, t_min, best->t, T, det, V, W, &fallback));
                    if (fallback) {
                        for (uint32_t l = 0; l < b.tri_count; ++l) {
                            Vec3f v0{b.v[0][l], b.v[1][l], b.v[2][l]};
                            Vec3f v1{b.v[3][l], b.v[4][l], b.v[5][l]};
                            Vec3f v2{b.v[6][l], b.v[7][l], b.v[8][l]};
                            float t, b1, b2;
                            if (intersect_triangle(wr, v0, v1, v2, t_min, best->t, &t, &b1, &b2)) {
                                *best = {t, b.prim[l], b1, b2, &b.v[0][0], l};
                                any = true;
                                if (kAny) break;
                            }
                        }
                    } else if (mask) {
                        any = true;
                        if (!kAny) {
                            while (mask) {
                                const int l = ctz(mask);
                                mask &= mask - 1;
                                const float inv = 1.0f / det[l];
                                const float t = T[l] * inv;
                                if (t < best->t)
                                    *best = {t, b.prim[l], V[l] * inv, W[l] * inv, &b.v[0][0],
                                             uint32_t(l)};
                            }
                        }
                    }
                    if (kAny && any) {
                        done = true;
                        break;
                    }
                }
                for (uint32_t i = 0; i < b.other_count; ++i) {
                    ++tested;
                    if (tree.prims->intersect(tree.others[b.other_first + i], ray, wr, t_min,
                                              best)) {
                        any = true;
                        if (kAny) break;
                    }
                }
                if ((kAny && any) || !b.more) {
                    done = kAny && any;
                    break;
                }
            }
            if (done) break;
            pop = true;
        }
        if (pop) {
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
