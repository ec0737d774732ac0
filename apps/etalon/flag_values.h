// Numbers in command-line values, parsed strictly (the whole text, finite), with the one-line bad-input
// message naming the flag.
#pragma once

#include <string>

namespace etalon::app {

// A finite decimal number; a leading '+' is accepted. Throws InputError("", flag, …) otherwise.
double ParseNumber(const std::string& text, const std::string& flag);

}  // namespace etalon::app
