// Elements inside solids: the parts of a surface that no light can reach or leave, such as the
// floor under a box that rests on it (McGuire's Cornell box: the floor is one quad running under
// both boxes). Left in, they are the classic shadow leak of radiosity: a patch that runs under a
// box shoots its mean radiosity — half of it from under the box, into the box — so the light its
// visible part reflects is lost, and the display's nodal averaging spreads their darkness onto
// the visible elements around the footprint (Cohen & Wallace, "Radiosity and Realistic Image
// Synthesis", §8.3: meshing that does not follow the geometry's discontinuities).
//
// An element is buried when every probe ray from just above its centroid — along its normal and
// at 60° from it in eight directions — meets the back face of some surface: it sees only the
// inside of a closed (or bottomless) solid. Every patch that holds a buried element is replaced
// by one patch per element, so that no patch shoots from inside a solid; a buried element's own
// patch has reflectance and emission 0, so that it neither reflects nor shoots (it receives
// nothing anyway). Buried elements stay in the mesh, so that the display and light maps still
// cover the whole surface, flagged (Element::buried) so that the display's nodal averaging
// leaves them out wherever a visible element shares the vertex. The other patches are unchanged.
#pragma once

#include "candela/radiosity/mesh.h"

namespace candela::radiosity {

// Isolates the buried elements (see above); returns how many there are.
int isolate_buried_elements(Mesh& mesh);

}  // namespace candela::radiosity
