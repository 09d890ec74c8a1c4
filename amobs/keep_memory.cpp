// keep_freed_memory() through glibc's mallopt.
#include "keep_memory.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace vepro::amobs {

void keep_freed_memory() {
#if defined(__GLIBC__)
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's upper limit for the threshold on 64-bit hosts
#endif
}

}  // namespace vepro::amobs
