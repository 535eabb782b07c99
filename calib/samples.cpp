#include "calib/samples.h"

#include <sys/mman.h>

#include <cstdint>

namespace gyrocal {

void ResizeLarge(Samples* v, size_t n) {
  v->resize(n);
  const size_t huge = size_t{1} << 21;
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(v->data()) + huge - 1) & ~(huge - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(v->data() + v->capacity())) & ~(huge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

}  // namespace gyrocal
