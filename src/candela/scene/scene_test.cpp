// light_type_name: every LightType has a name of its own, so that a light added to the enum is
// named in `candela info`, the viewer's panel and the JSON writer.
#include "candela/scene/scene.h"

#include <gtest/gtest.h>

#include <cstring>
#include <set>
#include <string>

namespace candela::scene {
namespace {

// Whether `t` is one of LightType's enumerators. The switch has no default and a missing case is
// an error here, so an enumerator added to LightType stops this file compiling until it is listed.
#pragma GCC diagnostic push
#pragma GCC diagnostic error "-Wswitch"
bool is_enumerator(LightType t) {
    switch (t) {
        case LightType::kPoint:
        case LightType::kDirectional:
        case LightType::kSpot:
        case LightType::kArea:
            return true;
    }
    return false;
}
#pragma GCC diagnostic pop

TEST(LightTypeName, EveryEnumeratorHasADistinctName) {
    // The enumerators have the values 0, 1, 2, ... (none is given one), so this visits each.
    std::set<std::string> names;
    int count = 0;
    for (int i = 0; is_enumerator(static_cast<LightType>(i)); ++i, ++count) {
        const char* name = light_type_name(static_cast<LightType>(i));
        ASSERT_NE(name, nullptr) << i;
        EXPECT_GT(std::strlen(name), 0u) << i;
        EXPECT_STRNE(name, "?") << i;
        EXPECT_TRUE(names.insert(name).second) << i << ": \"" << name << "\" names two";
    }
    EXPECT_GE(count, 4);
    EXPECT_STREQ(light_type_name(LightType::kPoint), "point");
    EXPECT_STREQ(light_type_name(LightType::kDirectional), "directional");
    EXPECT_STREQ(light_type_name(LightType::kSpot), "spot");
    EXPECT_STREQ(light_type_name(LightType::kArea), "area");
}

}  // namespace
}  // namespace candela::scene
