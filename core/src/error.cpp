#include "etalon/core/error.h"

#include <cstdio>
#include <cstdlib>

namespace etalon {

void CheckFailed(const char* expr, const char* file, int line, const std::string& detail) {
  std::fprintf(stderr, "etalon: internal error: check failed: %s (%s) at %s:%d\n", expr, detail.c_str(), file, line);
  std::abort();
}

}  // namespace etalon
