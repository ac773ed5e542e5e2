// Code compiled for an instruction set beyond the build's baseline (the project builds without
// -march; such code runs only where the processor is checked to have the set):
//
//   CANDELA_TARGET_BEGIN("avx512f")
//   ... functions ...
//   CANDELA_TARGET_END
//
// GCC's push_options/target pragmas, or clang's attribute push of the same target.
#pragma once

#define CANDELA_PRAGMA(x) _Pragma(#x)
#if defined(__clang__)
#define CANDELA_TARGET_BEGIN(isa) \
    CANDELA_PRAGMA(clang attribute push(__attribute__((target(isa))), apply_to = function))
#define CANDELA_TARGET_END CANDELA_PRAGMA(clang attribute pop)
#else
#define CANDELA_TARGET_BEGIN(isa) CANDELA_PRAGMA(GCC push_options) CANDELA_PRAGMA(GCC target(isa))
#define CANDELA_TARGET_END CANDELA_PRAGMA(GCC pop_options)
#endif
