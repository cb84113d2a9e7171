// One libFuzzer binary per target: MMVO_FUZZ_FUNCTION names the function of fuzz_targets.h.
#include "fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return mmvo::fuzz::MMVO_FUZZ_FUNCTION(data, size);
}
