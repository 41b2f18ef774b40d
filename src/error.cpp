#include "tpdm/error.hpp"

#include <algorithm>
#include <numeric>

namespace tpdm {

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
  // Levenshtein distance, with a transposition counted as one edit.
  auto distance = [](std::string_view a, std::string_view b) {
    std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i)
      for (std::size_t j = 1; j <= b.size(); ++j) {
        d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1])});
        if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    return d[a.size()][b.size()];
  };
  const std::string* best = nullptr;
  std::size_t best_distance = 0;
  for (const std::string& c : candidates) {
    const std::size_t d = distance(word, c);
    if (!best || d < best_distance) {
      best = &c;
      best_distance = d;
    }
  }
  // A typo: at most a third of the word wrong (and a prefix of a candidate counts).
  const bool prefix = best && word.size() >= 3 &&
                      std::any_of(candidates.begin(), candidates.end(), [&](const std::string& c) {
                        if (c.rfind(word, 0) == 0) {
                          best = &c;
                          return true;
                        }
                        return false;
                      });
  if (!best || (!prefix && best_distance > std::max<std::size_t>(1, word.size() / 3))) return "";
  return " (did you mean '" + *best + "'?)";
}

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
