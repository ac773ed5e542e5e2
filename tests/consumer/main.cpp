// Lights one point with the OpenGL equation through Candela's public headers; prints the value.
#include <candela/shading/lighting.h>

#include <cstdio>

int main() {
    candela::shading::GLLight light;  // directional along +z, white
    candela::shading::GLMaterial m;   // GL defaults: diffuse 0.8, ambient 0.2
    candela::shading::LightModel model;
    candela::Vec4f c = candela::shading::light_point(model, {&light, 1}, m, {0, 0, 0}, {0, 0, 1});
    std::printf("%.3f\n", c.x);  // 0.2·0.2 + 0.8 = 0.840
    return c.x > 0.839f && c.x < 0.841f ? 0 : 1;
}
