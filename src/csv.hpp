// Reading CSV tables (RFC 4180): manifests of tpdm eval and pair lists of
// tpdm batch. A UTF-8 BOM is skipped, lines end at LF, CRLF or CR, fields
// may be quoted ("a, b" and "say ""hi""" are one field each), lines whose
// first character is '#' and blank lines are skipped.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace tpdm::detail {

struct CsvLine {
  std::vector<std::string> fields;
  std::size_t line = 0;  // 1-based, of the line where the record starts
};

// Throws tpdm::Error (bad_input) with the file and line on an unterminated quote.
std::vector<CsvLine> parse_csv(std::string_view text, const std::string& name);

// A field as CSV writes it: quoted when it holds a comma, a quote, a line end
// or leading/trailing blanks (quotes doubled).
std::string csv_field(std::string_view value);

}  // namespace tpdm::detail
