// The MTL illumination models (Wavefront's "MTL material format", illum 0–10) mapped onto a
// material's classic coefficients (the local methods, Whitted) and onto the physical model the
// path tracer and the photon method read (scene::Material::model). One table, in
// docs/scene-format.md "Bare OBJ files":
//
//   illum  MTL                                         classic face              physical face
//   0      colour on, ambient off                      ka = ks = 0               Lambert kd
//   1      colour on, ambient on                       ks = 0                    Lambert kd
//   2      highlight on                                ka, kd, ks, Ns            normalized Phong
//   3      reflection on, ray trace on                 kr = Ks                   mirror kr (+ kd)
//   4      glass on, reflection ray traced             kr = Ks, kt = Tf          dielectric Ni
//   5      reflection: Fresnel on, ray traced          kr = Ks, Fresnel on       conductor, F0 = Ks
//   6      refraction on, reflection: Fresnel off      kr = Ks, kt = Tf          dielectric Ni
//   7      refraction on, reflection: Fresnel on       kr = 0, kt = Tf, Fresnel  dielectric Ni
//   8      reflection on, ray trace off                as 3 (traced anyway)      as 3
//   9      glass on, ray trace off                     kr = 0, kt = Tf           dielectric Ni
//   10     casts shadows onto invisible surfaces       as 2                      as 2
//
// Tf absent on a transparent model (4, 6, 7, 9) reads as clear glass, Tf = 1. Whitted's Fresnel
// on (5, 7): a dielectric reflects kt·F and transmits kt·(1 − F) (F exact, from Ni); an opaque
// mirror reflects Schlick's F with F0 = kr. The physical conductor of illum 5 has the real index
// η = (1 + √F0)/(1 − √F0), k = 0, per channel: the smooth boundary whose normal-incidence
// reflectance is Ks, rising to 1 at grazing. illum 0's "constant colour" is drawn lit, as 1
// without its ambient: Candela has no unlit shading that would not also be an emitter.
#pragma once

#include "candela/core/math.h"
#include "candela/scene/scene.h"

namespace candela::io {

// Sets m's kr, kt, ks, ka, fresnel, model and (illum 5) eta/k from illum, given the MTL's Ks
// (already in m->ks), Tf and whether the MTL gave Tf. m->illum is set too. illum outside
// [0, 10] is the caller's error to report.
void apply_mtl_illum(int illum, Vec3f tf, bool has_tf, scene::Material* m);

}  // namespace candela::io
