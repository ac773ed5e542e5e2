#include "candela/radiosity/hierarchical.h"

#include <chrono>
#include <cmath>

#include "candela/accel/intersector.h"
#include "candela/core/parallel.h"
#include "candela/core/progress.h"

namespace candela::radiosity {

namespace {

constexpr int kMaxSweeps = 10000;

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Link {
    int source;
    float f;  // F_{receiver ← source}
};

struct Node {
    Polygon poly;
    Vec3f normal, centroid;
    float area = 0;
    int root = -1;
    int child = -1;  // first of 4 consecutive children, -1 = leaf
    int parent = -1;
    Vec3f b, bg;     // radiance; gathered radiance (this level only)
    std::vector<Link> links;
};

class Solver {
public:
    Solver(const Mesh& mesh, const HierarchicalOptions& o) : mesh_(mesh), o_(o) {
        accel::Geometry g;
        accel::TriangleMesh tm;
        for (size_t p = 0; p < mesh.patches.size(); ++p) {
            const Patch& patch = mesh.patches[p];
            uint32_t base = static_cast<uint32_t>(tm.positions.size());
            for (int k = 0; k < patch.poly.n; ++k) tm.positions.push_back(patch.poly.p[k]);
            for (int k = 1; k + 1 < patch.poly.n; ++k)
                tm.indices.insert(tm.indices.end(), {base, base + k, base + k + 1});
            Node n;
            n.poly = patch.poly;
            n.normal = patch.normal;
            n.centroid = patch.centroid;
            n.area = patch.area;
            n.root = static_cast<int>(p);
            n.b = patch.emission;
            nodes_.push_back(n);
            max_emission_ = std::max(max_emission_, max_component(patch.emission));
            emitted_ += double(patch.emission.x + patch.emission.y + patch.emission.z) * patch.area;
        }
        g.meshes.push_back(std::move(tm));
        accel_ = accel::make_intersector(accel::Kind::kBvh, std::move(g));
        min_area_ = o.min_area > 0 ? o.min_area : mesh.total_area() * 2e-5f;
        vis_side_ = std::max(1, static_cast<int>(std::lround(std::sqrt(float(o.visibility_rays)))));
    }

    // One refinement pass over every pair of roots; returns whether any node was split.
    bool refine_all() {
        for (Node& n : nodes_) n.links.clear();
        splits_ = 0;
        const int np = static_cast<int>(mesh_.patches.size());
        for (int p = 0; p < np; ++p)
            for (int q = 0; q < np; ++q)
                if (p != q) refine(p, q);
        return splits_ > 0;
    }

    // Gather + push–pull sweeps until the change in power is below the threshold.
    void solve(HierarchicalSolution* out) {
        const int max_sweeps = o_.max_iterations > 0 ? o_.max_iterations : kMaxSweeps;
        const double emitted = std::max(emitted_, 1e-30);
        for (int sweep = 0; sweep < max_sweeps && !cancelled(); ++sweep) {
            parallel_for(static_cast<int64_t>(nodes_.size()), [&](int64_t i) {
                Node& n = nodes_[i];
                Vec3f g;
                for (const Link& l : n.links) g += nodes_[l.source].b * l.f;
                n.bg = mesh_.patches[n.root].reflectance * g;
            });
            std::vector<double> change(mesh_.patches.size(), 0.0);
            parallel_for(static_cast<int64_t>(mesh_.patches.size()), [&](int64_t r) {
                push_pull(static_cast<int>(r), Vec3f{}, &change[r]);
            });
            double total = 0;
            for (double c : change) total += c;
            ++out->iterations;
            out->residual = static_cast<float>(total / emitted);
            if (out->residual < o_.threshold) break;
        }
    }

    void collect(HierarchicalSolution* out) const {
        out->nodes = nodes_.size();
        for (const Node& n : nodes_) {
            out->links += n.links.size();
            if (n.child >= 0) continue;
            double f = 0;
            for (int a = int(&n - nodes_.data()); a >= 0; a = nodes_[a].parent)
                for (const Link& l : nodes_[a].links) f += l.f;
            out->max_row_sum = std::max(out->max_row_sum, f);
            Element e;
            e.poly = n.poly;
            e.normal = n.normal;
            e.centroid = n.centroid;
            e.area = n.area;
            e.patch = n.root;
            out->elements.push_back(e);
            out->radiance.push_back(n.b);
        }
    }

private:
    // Unoccluded centroid-to-disc estimate of F_{p ← q}, the refinement oracle's form factor.
    float estimate(const Node& p, const Node& q) const {
        Vec3f d = q.centroid - p.centroid;
        float r2 = dot(d, d);
        if (!(r2 > 0)) return 1;
        float r = std::sqrt(r2);
        // Nodes closer than their sizes: the centroid estimate means nothing; refine.
        if (r < radius(p) + radius(q)) return 1;
        float cp = std::max(0.0f, dot(p.normal, d) / r), cq = std::max(0.0f, -dot(q.normal, d) / r);
        return std::min(1.0f, cp * cq * q.area / (kPi * r2 + q.area));
    }

    static float radius(const Node& n) {
        float r = 0;
        for (int k = 0; k < n.poly.n; ++k) r = std::max(r, length(n.poly.p[k] - n.centroid));
        return r;
    }

    bool faces(const Node& a, const Node& b) const {
        for (int k = 0; k < b.poly.n; ++k)
            if (dot(b.poly.p[k] - a.centroid, a.normal) > 1e-6f * mesh_.scale) return true;
        return false;
    }

    void split(int i) {
        if (nodes_[i].child >= 0) return;
        Polygon kids[4];
        split4(nodes_[i].poly, kids);
        int first = static_cast<int>(nodes_.size());
        for (const Polygon& k : kids) {
            Node n;
            n.poly = k;
            n.normal = nodes_[i].normal;
            n.centroid = centroid(k);
            n.area = area(k);
            n.root = nodes_[i].root;
            n.b = nodes_[i].b;
            n.parent = i;
            nodes_.push_back(n);
        }
        nodes_[i].child = first;
        ++splits_;
    }

    // F_{dA(c_p) → q} × the fraction of visibility rays that arrive.
    float link_form_factor(const Node& p, const Node& q) const {
        float f = point_to_polygon(p.centroid, p.normal, q.poly);
        if (f <= 0) return 0;
        int seen = 0;
        const int s = vis_side_;
        for (int j = 0; j < s; ++j)
            for (int i = 0; i < s; ++i) {
                Vec3f y = point_at(q.poly, (i + 0.5f) / s, (j + 0.5f) / s);
                accel::Ray ray = accel::spawn_ray_to(p.centroid, p.normal, y);
                if (!accel_->occluded(ray, ray.t_max)) ++seen;
            }
        return f * float(seen) / float(s * s);
    }

    void refine(int p, int q) {
        if (!faces(nodes_[p], nodes_[q]) || !faces(nodes_[q], nodes_[p])) return;
        // HSA91's oracle looks both ways: F_pq small (q looks small from p) and F_qp small (p
        // looks small from q), so that a large receiver near its source is split too.
        const float f_pq = estimate(nodes_[p], nodes_[q]), f_qp = estimate(nodes_[q], nodes_[p]);
        const Vec3f rho = mesh_.patches[nodes_[p].root].reflectance;
        const float carried = max_component(rho * nodes_[q].b) * std::max(f_pq, f_qp);
        const bool p_small = nodes_[p].area <= min_area_, q_small = nodes_[q].area <= min_area_;
        if (carried <= o_.bf_epsilon * max_emission_ || (p_small && q_small)) {
            float ff = link_form_factor(nodes_[p], nodes_[q]);
            if (ff > 0) nodes_[p].links.push_back({q, ff});
            return;
        }
        if (!q_small && (f_pq > f_qp || p_small)) {
            split(q);
            int c = nodes_[q].child;
            for (int k = 0; k < 4; ++k) refine(p, c + k);
        } else {
            split(p);
            int c = nodes_[p].child;
            for (int k = 0; k < 4; ++k) refine(c + k, q);
        }
    }

    // Pushes gathered radiance down, returns B, area-averaged back up (HSA91 §3.2).
    Vec3f push_pull(int i, Vec3f down, double* change) {
        Node& n = nodes_[i];
        down += n.bg;
        Vec3f b;
        if (n.child < 0) {
            b = mesh_.patches[n.root].emission + down;
            Vec3f d = b - n.b;
            *change += (std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z)) * n.area;
        } else {
            const int c = n.child;
            for (int k = 0; k < 4; ++k) {
                Vec3f bc = push_pull(c + k, down, change);
                b += bc * nodes_[c + k].area;
            }
            b = b / n.area;
        }
        nodes_[i].b = b;
        return b;
    }

    const Mesh& mesh_;
    HierarchicalOptions o_;
    std::unique_ptr<accel::Intersector> accel_;
    std::vector<Node> nodes_;
    float min_area_ = 0;
    float max_emission_ = 0;
    double emitted_ = 0;
    int vis_side_ = 2;
    int64_t splits_ = 0;
};

}  // namespace

HierarchicalSolution solve_hierarchical(const Mesh& mesh, const HierarchicalOptions& options) {
    auto t0 = std::chrono::steady_clock::now();
    HierarchicalSolution out;
    Solver solver(mesh, options);
    for (int round = 0; round <= std::max(0, options.refinements) && !cancelled(); ++round) {
        auto t1 = std::chrono::steady_clock::now();
        bool split = solver.refine_all();
        out.form_factor_seconds += seconds_since(t1);
        solver.solve(&out);
        if (!split && round > 0) break;
    }
    solver.collect(&out);
    out.solve_seconds = seconds_since(t0);
    return out;
}

}  // namespace candela::radiosity
