// tinygltf's implementation, compiled once for io/gltf.cpp. Debian's header is configured for
// nlohmann-json (<nlohmann/json.hpp>, the project's JSON library). Debian's libtinygltf.so is not
// linked: it would duplicate these definitions.
//
// Without stb_image (TINYGLTF_NO_STB_IMAGE, which io/gltf.cpp defines too: the class's default
// image loader depends on it). tinygltf's own loader decodes every image while it parses, before
// Candela has checked anything — an image in a buffer view is handed over with the view's offset
// and length unchecked against its buffer, and a crafted .glb made stb_image read far out of
// bounds. Compiled without it, tinygltf can decode nothing: io/gltf.cpp installs a callback that
// keeps the encoded bytes, and decodes each image itself once its buffer view is checked.
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
