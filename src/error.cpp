#include "tpdm/error.hpp"

namespace tpdm {

void throw_input_error(const std::string& path, std::size_t line, const std::string& message) {
  std::string text;
  text.reserve(path.size() + message.size() + 24);
  text.append(path);
  if (line > 0) text.append(":").append(std::to_string(line));
  text.append(": ").append(message);
  throw Error(ErrorCode::bad_input, text);
}

}  // namespace tpdm
