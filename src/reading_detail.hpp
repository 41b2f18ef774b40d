// Internal helpers shared by the format readers.
#pragma once

#include <charconv>
#include <cmath>
#include <span>
#include <string>
#include <string_view>

#include "tpdm/error.hpp"
#include "tpdm/io.hpp"

namespace tpdm::detail {

// A cursor over text that knows its line number, for error messages.
class TextCursor {
 public:
  TextCursor(const char* begin, const char* end, const std::string& name, std::size_t first_line = 1)
      : p_(begin), end_(end), name_(name), line_(first_line) {}

  std::size_t line() const { return line_; }
  bool at_end() const { return p_ >= end_; }
  const char* position() const { return p_; }
  const std::string& name() const { return name_; }

  [[noreturn]] void fail(const std::string& message) const {
    throw_input_error(name_, line_, message);
  }

  // Skips spaces, tabs and carriage returns, not newlines.
  void skip_blanks() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r' || *p_ == '\f' || *p_ == '\v')) ++p_;
  }
  // Skips all white space and '#' comments, counting lines.
  void skip_space_and_comments() {
    while (p_ < end_) {
      const char c = *p_;
      if (c == '\n') {
        ++line_;
        ++p_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        ++p_;
      } else if (c == '#') {
        while (p_ < end_ && *p_ != '\n') ++p_;
      } else {
        break;
      }
    }
  }
  // Moves past the end of the current line.
  void next_line() {
    while (p_ < end_ && *p_ != '\n') ++p_;
    if (p_ < end_) {
      ++p_;
      ++line_;
    }
  }
  // Next token on the current line; empty at the end of the line or at '#'.
  std::string_view token_on_line() {
    skip_blanks();
    if (p_ >= end_ || *p_ == '\n' || *p_ == '#') return {};
    return take_token();
  }
  // Next token anywhere, across lines and comments; empty at end of file.
  std::string_view token_any() {
    skip_space_and_comments();
    if (p_ >= end_) return {};
    return take_token();
  }

 private:
  std::string_view take_token() {
    const char* start = p_;
    while (p_ < end_ && !is_space(*p_) && *p_ != '#') ++p_;
    return {start, static_cast<std::size_t>(p_ - start)};
  }
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
  }

  const char* p_;
  const char* end_;
  std::string name_;
  std::size_t line_;
};

// Parses a whole token as a finite double; fails with a clear message.
double parse_coordinate(const TextCursor& cursor, std::string_view token, const char* what);

// Parses a whole token as an integer (an OBJ "a/b/c" reference gives "a").
long long parse_integer(const TextCursor& cursor, std::string_view token, const char* what);

// Collects polygons, fan-triangulates them and repairs what can be repaired.
class MeshBuilder {
 public:
  explicit MeshBuilder(const std::string& name) : name_(name) {}

  Mesh& mesh() { return mesh_; }
  void reserve(std::size_t vertices, std::size_t faces);
  void add_point(const Vec3& p) { mesh_.points.push_back(p); }
  // Indices must be valid vertex indices (checked by the reader, which knows the line).
  void add_polygon(std::span<const Index> polygon);
  void count_polygons(std::size_t n) { polygons_ += n; }  // faces set directly in mesh()

  // Drops degenerate triangles, counts unreferenced vertices, rejects empty meshes.
  Mesh finish(ReadReport* report);

 private:
  std::string name_;
  Mesh mesh_;
  std::size_t polygons_ = 0;
};

Mesh parse_off(std::string_view bytes, const std::string& name, ReadReport* report);
Mesh parse_obj(std::string_view bytes, const std::string& name, ReadReport* report);
Mesh parse_ply(std::string_view bytes, const std::string& name, ReadReport* report);
Mesh parse_stl(std::string_view bytes, const std::string& name, ReadReport* report);

}  // namespace tpdm::detail
