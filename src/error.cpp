#include "tpdm/error.hpp"

namespace tpdm {

void throw_input_error(const std::string& path, std::size_t line, const std::string& message) {
  std::string text;
  text.reserve(path.size() + message.size() + 24);
  text.append(path);
  if (line > 0) text.append(":").append(std::to_string(line));
  text.append(": ");
  // Quoted tokens come from the file: no control character may reach the terminal.
  for (char c : message) {
    const auto u = static_cast<unsigned char>(c);
    text.push_back(u < 0x20 || u == 0x7f ? '?' : c);
  }
  throw Error(ErrorCode::bad_input, text);
}

}  // namespace tpdm
