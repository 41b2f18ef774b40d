#include "csv.hpp"

#include "tpdm/error.hpp"

namespace tpdm::detail {

std::vector<CsvLine> parse_csv(std::string_view text, const std::string& name) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::vector<CsvLine> out;
  std::size_t i = 0, line = 1;
  const std::size_t n = text.size();
  auto at_line_end = [&](std::size_t k) { return k < n && (text[k] == '\n' || text[k] == '\r'); };
  auto skip_line_end = [&](std::size_t& k) {
    if (k < n && text[k] == '\r') ++k;
    if (k < n && text[k] == '\n') ++k;
    ++line;
  };
  while (i < n) {
    // Blank and comment lines.
    if (at_line_end(i)) {
      skip_line_end(i);
      continue;
    }
    if (text[i] == '#') {
      while (i < n && !at_line_end(i)) ++i;
      skip_line_end(i);
      continue;
    }
    CsvLine record;
    record.line = line;
    std::string field;
    for (;;) {
      std::size_t q = i;
      while (q < n && (text[q] == ' ' || text[q] == '\t')) ++q;
      if (q < n && text[q] == '"') i = q;
      if (i < n && text[i] == '"') {
        const std::size_t opened = line;
        ++i;
        for (;;) {
          if (i >= n) throw_input_error(name, opened, "unterminated quoted field");
          if (text[i] == '"') {
            if (i + 1 < n && text[i + 1] == '"') {
              field += '"';
              i += 2;
              continue;
            }
            ++i;
            break;
          }
          if (text[i] == '\n' || (text[i] == '\r' && (i + 1 >= n || text[i + 1] != '\n'))) ++line;
          field += text[i++];
        }
        while (i < n && text[i] != ',' && !at_line_end(i)) field += text[i++];  // after the closing quote
      } else {
        while (i < n && text[i] != ',' && !at_line_end(i)) field += text[i++];
        // Unquoted fields lose their surrounding blanks ("a, b").
        const std::size_t b = field.find_first_not_of(" \t"), e = field.find_last_not_of(" \t");
        field = b == std::string::npos ? std::string() : field.substr(b, e - b + 1);
      }
      record.fields.push_back(std::move(field));
      field.clear();
      if (i < n && text[i] == ',') {
        ++i;
        continue;
      }
      break;
    }
    skip_line_end(i);
    out.push_back(std::move(record));
  }
  return out;
}

std::string csv_field(std::string_view value) {
  const bool quote = value.find_first_of(",\"\r\n") != std::string_view::npos ||
                     (!value.empty() && (value.front() == ' ' || value.back() == ' '));
  if (!quote) return std::string(value);
  std::string out = "\"";
  for (char c : value) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace tpdm::detail
