// The one error type of Candela. Input errors carry the file, line and column (1-based; 0 = unknown)
// so the CLI can print `scene.json:12:7: "fov" must be a number in (0, 180)`.
#pragma once

#include <stdexcept>
#include <string>

namespace candela {

class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message) : std::runtime_error(message), message_(message) {}
    Error(std::string file, int line, int column, const std::string& message)
        : std::runtime_error(format(file, line, column, message)),
          message_(message),
          file_(std::move(file)),
          line_(line),
          column_(column) {}

    const std::string& message() const { return message_; }
    const std::string& file() const { return file_; }
    int line() const { return line_; }
    int column() const { return column_; }

    // "file:line:column: message", leaving out what is unknown.
    static std::string format(const std::string& file, int line, int column, const std::string& msg);

private:
    std::string message_;
    std::string file_;
    int line_ = 0;
    int column_ = 0;
};

// Warnings (repaired input, ignored settings) go to a sink the application installs; the library
// never prints on its own. The default sink drops them.
using WarningSink = void (*)(const std::string& message);
void set_warning_sink(WarningSink sink);
void warn(const std::string& message);

}  // namespace candela
