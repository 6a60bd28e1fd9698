// The one error type of HarnessTwin (DESIGN.md, "Errors"): bad input names the file, the place in it
// (line, element, byte offset), the field, what was expected and what was found. The CLI prints
// what() on one line and exits 2; InternalError exits 3.
#pragma once

#include <stdexcept>
#include <string>

namespace twin {

class InputError : public std::runtime_error {
 public:
  // `where` is a human place: "line 12", "byte 4096", "<joint name=\"a3\">", "point 17".
  InputError(std::string file, std::string where, std::string field, std::string expected,
             std::string found);

  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }
  const std::string& field() const { return field_; }
  const std::string& expected() const { return expected_; }
  const std::string& found() const { return found_; }

 private:
  std::string file_, where_, field_, expected_, found_;
};

// A failure of ours, not of the input (an invariant broken, a library call failing unexpectedly).
class InternalError : public std::runtime_error {
 public:
  explicit InternalError(const std::string& what) : std::runtime_error(what) {}
};

// "line N" helper for messages.
std::string lineRef(long line);

}  // namespace twin
