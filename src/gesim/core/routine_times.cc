#include "gesim/core/routine_times.h"

namespace gesim {

namespace {
constexpr const char* kNames[kRoutineCount] = {"assembly", "factorisation", "solve", "multiply",
                                               "add"};
}  // namespace

const char* ToString(Routine routine) { return kNames[static_cast<int>(routine)]; }

}  // namespace gesim
