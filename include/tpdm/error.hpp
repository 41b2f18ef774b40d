// Errors raised by the library. Each carries an exit code for the command
// and a one-line message of the form "FILE:LINE: what" (or "FILE: what").
#pragma once

#include <cstddef>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace tpdm {

enum class ErrorCode : int {
  internal = 1,   // a bug or an unexpected failure of a dependency
  usage = 2,      // bad command line or bad option value
  bad_input = 3,  // a mesh file that cannot be read or used
  output = 4,     // an output file that cannot be written
  // 5 is the command's "calibration target not reached"
  insufficient_memory = 6,  // the input needs more memory than the machine has (known before the work)
};

class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
  ErrorCode code() const noexcept { return code_; }

 private:
  ErrorCode code_;
};

// " (did you mean 'x'?)" for the candidate closest to `word` in edit
// distance, when it is close enough to be a typo; "" otherwise.
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

// "path:line: message" (line 0 means: no line applies).
[[noreturn]] void throw_input_error(const std::string& path, std::size_t line,
                                    const std::string& message);

}  // namespace tpdm
