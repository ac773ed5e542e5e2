// The memory budget (app/memory_budget.h): sizes as the command line spells them, the machine's
// memory, and the refusal's message.
#include "candela/app/memory_budget.h"

#include <gtest/gtest.h>

#include "candela/core/error.h"

namespace candela::app {
namespace {

TEST(MemoryBudget, SizesInBinaryUnits) {
    EXPECT_EQ(parse_size("4G"), 4ull << 30);
    EXPECT_EQ(parse_size("512M"), 512ull << 20);
    EXPECT_EQ(parse_size("512MiB"), 512ull << 20);
    EXPECT_EQ(parse_size("1.5t"), 3ull << 39);
    EXPECT_EQ(parse_size("64k"), 65536u);
    EXPECT_EQ(parse_size("1000"), 1000u);
    for (const char* bad : {"", "G", "4Q", "-1G", "0", "4 G", "nan", "1e30T"})
        EXPECT_THROW(parse_size(bad), Error) << bad;
}

TEST(MemoryBudget, TheMachinesMemoryAndTheDefaultLimit) {
    const MachineMemory m = machine_memory();
    EXPECT_GT(m.physical, 64ull << 20);
    EXPECT_LE(m.usable(), m.physical);
    EXPECT_EQ(default_memory_limit(m), m.usable() / 4 * 3);
}

TEST(MemoryBudget, AnEstimateOverTheLimitIsAnErrorThatGivesBoth) {
    render::MemoryEstimate e;
    e.pixels = 1000;
    e.frame_bytes = 88000;
    e.scene_bytes = 12000;
    EXPECT_NO_THROW(check_memory_budget(e, 100000, "x"));
    try {
        check_memory_budget(e, 99999, "scene.json at 100x10");
        ADD_FAILURE();
    } catch (const Error& err) {
        const std::string m = err.what();
        EXPECT_NE(m.find("scene.json at 100x10: the render needs about 97.7 KiB"),
                  std::string::npos)
            << m;
        EXPECT_NE(m.find("88 bytes per pixel"), std::string::npos) << m;
        EXPECT_NE(m.find("more than the limit of 97.7 KiB (--max-memory)"), std::string::npos) << m;
        EXPECT_NE(m.find("this machine has "), std::string::npos) << m;
    }
}

}  // namespace
}  // namespace candela::app
