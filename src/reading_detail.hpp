// Internal helpers shared by the format readers.
#pragma once

#include <charconv>
#include <cmath>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tpdm/error.hpp"
#include "tpdm/io.hpp"

namespace tpdm::detail {

// A cursor over text that knows its line number, for error messages. Lines
// end at "\n", "\r\n" or a lone "\r" (old Mac files). With `continuations`
// (OBJ), a backslash at the end of a line joins the next line to it.
class TextCursor {
 public:
  TextCursor(const char* begin, const char* end, const std::string& name, std::size_t first_line = 1,
             bool continuations = false)
      : p_(begin), end_(end), name_(name), line_(first_line), continuations_(continuations) {}

  std::size_t line() const { return line_; }
  bool at_end() const { return p_ >= end_; }
  const char* position() const { return p_; }
  const std::string& name() const { return name_; }

  [[noreturn]] void fail(const std::string& message) const {
    throw_input_error(name_, line_, message);
  }

  // Skips spaces, tabs and the "\r" of "\r\n", not line ends (nor, with
  // continuations, a backslash and the line end after it).
  void skip_blanks() {
    while (p_ < end_) {
      const char c = *p_;
      if (c == ' ' || c == '\t' || c == '\f' || c == '\v' || (c == '\r' && !line_end_at(p_))) {
        ++p_;
      } else if (c == '\\' && continuations_ && continuation_at(p_)) {
        ++p_;
        skip_line_end();
      } else {
        break;
      }
    }
  }
  // Skips all white space and '#' comments, counting lines.
  void skip_space_and_comments() {
    while (p_ < end_) {
      skip_blanks();
      if (p_ >= end_) break;
      if (line_end_at(p_)) {
        skip_line_end();
      } else if (*p_ == '#') {
        while (p_ < end_ && !line_end_at(p_)) ++p_;
      } else {
        break;
      }
    }
  }
  // Moves past the end of the current line.
  void next_line() {
    while (p_ < end_ && !line_end_at(p_)) {
      if (*p_ == '\\' && continuations_ && continuation_at(p_)) {
        ++p_;
        skip_line_end();
      } else {
        ++p_;
      }
    }
    skip_line_end();
  }
  // Next token on the current line; empty at the end of the line or at '#'.
  std::string_view token_on_line() {
    skip_blanks();
    if (p_ >= end_ || line_end_at(p_) || *p_ == '#') return {};
    return take_token();
  }
  // Next token anywhere, across lines and comments; empty at end of file.
  std::string_view token_any() {
    skip_space_and_comments();
    if (p_ >= end_) return {};
    return take_token();
  }
  // The rest of the current line, without its line end (the cursor stays at it).
  std::string_view rest_of_line() {
    const char* start = p_;
    while (p_ < end_ && !line_end_at(p_)) ++p_;
    return {start, static_cast<std::size_t>(p_ - start)};
  }

 private:
  // "\n", or a "\r" that no "\n" follows.
  bool line_end_at(const char* q) const { return *q == '\n' || (*q == '\r' && (q + 1 == end_ || q[1] != '\n')); }
  // A backslash followed by blanks up to the line end.
  bool continuation_at(const char* q) const {
    ++q;
    while (q < end_ && (*q == ' ' || *q == '\t' || (*q == '\r' && !line_end_at(q)))) ++q;
    return q < end_ && line_end_at(q);
  }
  void skip_line_end() {
    while (p_ < end_ && !line_end_at(p_)) ++p_;  // blanks of a continuation
    if (p_ < end_) {
      ++p_;
      ++line_;
    }
  }
  std::string_view take_token() {
    const char* start = p_;
    while (p_ < end_ && !is_space(*p_) && *p_ != '#' && !(*p_ == '\\' && continuations_ && continuation_at(p_))) ++p_;
    return {start, static_cast<std::size_t>(p_ - start)};
  }
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
  }

  const char* p_;
  const char* end_;
  std::string name_;
  std::size_t line_;
  bool continuations_;
};

// Bytes of a UTF-8 byte-order mark at the start (0 or 3).
inline std::size_t bom_size(std::string_view bytes) { return bytes.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0; }

// Parses a whole token as a finite double; fails with a clear message.
double parse_coordinate(const TextCursor& cursor, std::string_view token, const char* what);
// Parses a whole token as a double, NaN and infinities accepted (properties
// that the metric does not use are checked for their type only).
double parse_any_number(const TextCursor& cursor, std::string_view token, const char* what);

// Parses a whole token as an integer (an OBJ "a/b/c" reference gives "a").
long long parse_integer(const TextCursor& cursor, std::string_view token, const char* what);

// Polygons of up to this many vertices are fan-triangulated from their first
// vertex (what most tools do); larger ones by recursive ear cutting, which
// makes no hub (docs/choices.md, "Reading").
inline constexpr std::size_t kFanLimit = 8;

// Collects polygons, triangulates them and repairs what can be repaired.
class MeshBuilder {
 public:
  explicit MeshBuilder(const std::string& name) : name_(name) {}

  Mesh& mesh() { return mesh_; }
  void reserve(std::size_t vertices, std::size_t faces);
  void add_point(const Vec3& p) { mesh_.points.push_back(p); }
  // Indices must be valid vertex indices (checked by the reader, which knows the line).
  void add_polygon(std::span<const Index> polygon);
  // A triangle strip (PLY tristrips): triangles of alternating orientation;
  // those with a repeated index (the strip's joins) are not faces and are skipped.
  void add_strip(std::span<const Index> strip);
  void count_polygons(std::size_t n) { polygons_ += n; }  // faces set directly in mesh()
  void warn(std::string message) { extra_warnings_.push_back(std::move(message)); }

  // Drops degenerate triangles, counts unreferenced vertices, rejects empty meshes.
  Mesh finish(ReadReport* report);

 private:
  std::string name_;
  Mesh mesh_;
  std::size_t polygons_ = 0;
  std::vector<Index> ring_, next_;  // recursive ear cutting
  std::vector<std::string> extra_warnings_;
};

// The format a file's first bytes show; throws bad_input when they show none.
MeshFormat detect_format(std::string_view bytes, const std::string& name);

Mesh parse_off(std::string_view bytes, const std::string& name, ReadReport* report);
Mesh parse_obj(std::string_view bytes, const std::string& name, ReadReport* report);
Mesh parse_ply(std::string_view bytes, const std::string& name, ReadReport* report, const std::string& values = "");
Mesh parse_stl(std::string_view bytes, const std::string& name, ReadReport* report);

}  // namespace tpdm::detail
