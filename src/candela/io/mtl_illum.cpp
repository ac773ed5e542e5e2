#include "candela/io/mtl_illum.h"

#include <algorithm>
#include <cmath>

namespace candela::io {

void apply_mtl_illum(int illum, Vec3f tf, bool has_tf, scene::Material* m) {
    m->illum = illum;
    const Vec3f t = has_tf ? tf : Vec3f(1);
    switch (illum) {
        case 0:
            m->ka = Vec3f(0);
            m->ks = Vec3f(0);  // and so, by the auto model's rule, Lambert
            break;
        case 1:
            m->ks = Vec3f(0);
            break;
        case 3:
        case 8:
            m->kr = m->ks;
            break;
        case 4:
        case 6:
            m->kr = m->ks;
            m->kt = t;
            break;
        case 5: {
            m->kr = m->ks;
            m->fresnel = true;
            m->model = scene::BsdfModel::kConductor;
            m->roughness = 0;
            for (int c = 0; c < 3; ++c) {
                const float s = std::sqrt(std::clamp(m->ks[c], 0.0f, 0.998f));
                m->eta[c] = (1 + s) / (1 - s);
                m->k[c] = 0;
            }
            break;
        }
        case 7:
            m->kr = Vec3f(0);
            m->kt = t;
            m->fresnel = true;
            break;
        case 9:
            m->kr = Vec3f(0);
            m->kt = t;
            break;
        default:  // 2, 10: the classic coefficients as they are
            break;
    }
}

}  // namespace candela::io
