#pragma once
// Streaming CSV output for long runs: a header row, numbers at full precision (max_digits10), and only
// whole rows ever reach the file, so a run that fails or is interrupted leaves a valid CSV.

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "gyro/errors.hpp"

namespace gyro::cli {

class CsvWriter {
 public:
  /// Opens `path` ("-" = standard output) and writes the header row.
  /// @throws InvalidParameter naming the path when it cannot be opened.
  CsvWriter(const std::string& path, std::vector<std::string> columns, std::string option_name = "out")
      : columns_(std::move(columns)) {
    if (path == "-") {
      fd_ = STDOUT_FILENO;
    } else {
      fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd_ < 0)
        throw InvalidParameter(option_name, "a writable file", "'" + path + "' (" + std::strerror(errno) + ")");
      owned_ = true;
    }
    for (std::size_t i = 0; i < columns_.size(); ++i) buffer_ += (i ? "," : "") + columns_[i];
    buffer_ += '\n';
    flush();
  }
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  ~CsvWriter() {
    try {
      flush();
    } catch (...) {
    }
    if (owned_) ::close(fd_);
  }

  void row(std::initializer_list<double> values) { row(std::span<const double>(values.begin(), values.size())); }
  void row(const std::vector<double>& values) { row(std::span<const double>(values)); }
  /// Appends one row; it reaches the file whole (buffered, written in blocks of whole rows).
  void row(std::span<const double> values) {
    if (values.size() != columns_.size())
      throw std::logic_error("CsvWriter: row of " + std::to_string(values.size()) + " values for " +
                             std::to_string(columns_.size()) + " columns");
    char num[32];
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (i) buffer_ += ',';
      const auto r = std::to_chars(num, num + sizeof num, values[i], std::chars_format::general,
                                   std::numeric_limits<double>::max_digits10);
      buffer_.append(num, r.ptr);
    }
    buffer_ += '\n';
    ++rows_;
    if (buffer_.size() >= kBlock) flush();
  }
  /// Writes the buffered rows.
  void flush() {
    std::size_t done = 0;
    while (done < buffer_.size()) {
      const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error(std::string("writing CSV output failed: ") + std::strerror(errno));
      }
      done += static_cast<std::size_t>(n);
    }
    buffer_.clear();
  }
  long rows() const { return rows_; }

 private:
  static constexpr std::size_t kBlock = 1 << 16;
  std::vector<std::string> columns_;
  std::string buffer_;
  int fd_ = -1;
  bool owned_ = false;
  long rows_ = 0;
};

}  // namespace gyro::cli
