#include "core/thread_priority.h"

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#endif

namespace mmvo {

bool LowerThreadPriority(int nice, std::string* error) {
#ifdef __linux__
  if (nice <= 0) return true;
  if (setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), nice) != 0) {
    *error = std::string("setpriority(") + std::to_string(nice) + "): " + std::strerror(errno);
    return false;
  }
#else
  (void)nice;
  (void)error;
#endif
  return true;
}

}  // namespace mmvo
