#include "flag_values.h"

#include <charconv>
#include <cmath>

#include "etalon/core/error.h"

namespace etalon::app {

double ParseNumber(const std::string& text, const std::string& flag) {
  double value = 0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;  // from_chars rejects a leading '+', users write it
  const auto r = std::from_chars(begin, end, value);
  if (text.empty() || r.ec != std::errc() || r.ptr != end || !std::isfinite(value))
    throw InputError("", flag, "expected a finite number, got \"" + text + "\"");
  return value;
}

}  // namespace etalon::app
