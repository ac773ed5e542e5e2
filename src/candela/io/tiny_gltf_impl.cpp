// tinygltf's implementation, compiled once for io/gltf.cpp. Debian's header is configured for
// nlohmann-json (<nlohmann/json.hpp>, the project's JSON library) and stb_image (<stb_image.h>
// from libstb-dev's include folder); it never defines STB_IMAGE_IMPLEMENTATION itself, so the
// stb_image code comes from libstb, as for io/image.cpp, and no symbol is defined twice.
// Debian's libtinygltf.so is not linked: it would duplicate these definitions.
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
