// InputError: bad user input (a file, and the field in it that is wrong). Every module throws it
// for input it refuses; the CLI prints what() as one line and exits with code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace feasiflow::common {

class InputError : public std::runtime_error {
 public:
  // file: the file (or folder) at fault; field: the JSON field, CSV row or mesh element at fault
  // (may be empty); message: what is wrong with it.
  InputError(const std::string& file, const std::string& field, const std::string& message)
      : std::runtime_error(file + (field.empty() ? "" : ": " + field) + ": " + message),
        file_(file),
        field_(field),
        message_(message) {}

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  std::string field_;
  std::string message_;
};

}  // namespace feasiflow::common
