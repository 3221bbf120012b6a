#pragma once
//! The error every input check throws: one message naming the field, where it came from, the value
//! and what is allowed. The command turns it into exit status 2 with nothing written.

#include <stdexcept>
#include <string>

namespace platoon {

struct ValidationError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

}  // namespace platoon
