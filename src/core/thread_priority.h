// Internal: lowering the calling thread's scheduling priority (Linux: its niceness, set through its
// thread id; elsewhere nothing). Used for the work that should only take the CPU the frame threads
// leave: the background bundle adjustment, the simulated camera's decoder of a realtime replay.
#pragma once

#include <string>

namespace mmvo {

// Sets the calling thread's niceness to `nice` (> 0; 0 or less: nothing). False with *error set
// when the system refuses; the thread then keeps its priority.
bool LowerThreadPriority(int nice, std::string* error);

}  // namespace mmvo
