// Adaptive element subdivision (Cohen, Greenberg, Immel & Brock 1986, adaptive subdivision of
// elements): after a solve, every element whose radiosity differs from an edge neighbour's by
// more than a threshold is split into 4 (mesh.h split4) — new elements of the same patch, so the
// shooters stay as they were and only the receivers are refined where radiosity changes fast
// (shadow boundaries, corners) — and the scene is solved again on the refined mesh, up to N
// rounds.
//
// The criterion compares reflected luminance, Y(B_e − E_e) with Rec.709 weights, against the
// largest reflected luminance in the scene: |ΔY| > threshold · max Y. Emission is left out so
// that a light's edge does not refine its surroundings by itself. Neighbours are elements of one
// facing (normals within ~25°, as the display welds) whose edges overlap along a segment: a
// small element's edge midpoint lying on a larger element's edge counts, so elements of
// different levels are neighbours too.
//
// Cost, stated plainly: every round re-solves from scratch on the refined mesh — a new
// patch × element form-factor matrix (rows computed as the solver needs them) and a new
// solve — so N rounds cost about N + 1 solves of growing size. Reusing rows would need per-
// element factors, which the hemicube's item buffer does not give (splitting changes what
// every pixel shows).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "candela/radiosity/mesh.h"
#include "candela/radiosity/solver.h"

namespace candela::radiosity {

// Per element: 1 where it should be split — its reflected luminance differs from an edge
// neighbour's by more than threshold · (the scene's largest), and its halves would still be at
// least min_element_size long (longest edge / 2 ≥ min_element_size).
std::vector<uint8_t> elements_to_split(const Mesh& mesh, std::span<const Vec3f> radiance,
                                       float threshold, float min_element_size);

// Replaces each marked element by its 4 split4 pieces (same patch, same normal); keeps the
// elements grouped by patch. Returns the number of elements split.
int split_elements(Mesh& mesh, std::span<const uint8_t> split);

struct AdaptiveReport {
    std::vector<int> split;  // elements split in each round
    int solves = 0;          // solves run (rounds + 1 at most)
};

// Solves, then up to options.adaptive_levels rounds of split + solve again; stops early when
// no element is marked. The mesh is refined in place; the returned solution belongs to it
// (form-factor and solve seconds summed over every solve). Throws candela::Error for the
// hierarchical solver, which refines its own quadtrees.
Solution solve_adaptive(Mesh& mesh, const SolveOptions& solve, const MeshOptions& options,
                        AdaptiveReport* report = nullptr);

}  // namespace candela::radiosity
