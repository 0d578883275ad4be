// The one exception type of the host-side libraries: bad user input. Its message is a
// single line that names the file and, where it applies, the line and column or JSON
// path; the CLI prints it and exits 2.
#pragma once

#include <stdexcept>
#include <string>

namespace magnav {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace magnav
