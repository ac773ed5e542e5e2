#include "candela/io/mitsuba.h"

#include <gtest/gtest.h>

namespace candela::io {
namespace {

}  // namespace
}  // namespace candela::io
