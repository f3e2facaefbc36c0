#pragma once
// The CLI's one output layer: every output path is checked before the run (main does it for the options
// kOutputOptions names, whichever subcommand has them), a file is opened only when its first whole record is
// ready to be written (so a run refused for a bad option leaves an existing file untouched), only whole
// records ever reach it (a failed write is rolled back to the last whole record), every write and close is
// checked (IoError: exit status 4, naming the file and the errno text), and whole files (the JSON summary)
// are replaced atomically (a temporary file in the same directory, then rename).

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cli/run_context.hpp"
#include "gyro/errors.hpp"

namespace gyro::cli {

/// An output could not be written or closed: exit status 4 (main). The message names the file and the errno text.
class IoError : public std::runtime_error {
 public:
  IoError(const std::string& path, std::string_view doing, int err)
      : std::runtime_error(std::string(doing) + " " + describe(path) + " failed: " + std::strerror(err)), path_(path) {}
  const std::string& path() const noexcept { return path_; }
  /// "'path'", or "standard output" for "-".
  static std::string describe(const std::string& path) { return path == "-" ? "standard output" : "'" + path + "'"; }

 private:
  std::string path_;
};

/// The first I/O error met where it could not be thrown (a destructor); main reports it and exits 4. Per
/// thread: a sweep's points run on several (cli/run_context.hpp).
inline std::string& pending_io_error() {
  thread_local std::string message;
  return message;
}
inline void record_io_error(const std::string& message) {
  if (pending_io_error().empty()) pending_io_error() = message;
}

/// The options main checks as output paths before the run, in every subcommand that has them. (horizon's
/// --nmea checks its own path and collision for now; adding it here replaces that check by this one.)
inline constexpr std::array<std::string_view, 4> kOutputOptions = {"--out", "--marks", "--summary", "--checkpoint"};

struct OutputPath {
  std::string option;  ///< as typed, without the dashes ("out", "marks")
  std::string path;    ///< "-" = standard output
};

namespace detail {

/// What identifies an output file: device and inode when it exists, else its absolute, normalised path.
/// Empty for something that is not a regular file (a terminal, /dev/null): those may be shared.
inline std::string output_identity(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) return {};
    return "inode " + std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
  }
  std::error_code ec;
  const auto p = std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec), ec);
  return "path " + (ec ? path : p.string());
}

inline std::string parent_directory(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

}  // namespace detail

/// Checks one output path without creating or truncating anything: "-", an existing writable file or device
/// (not a directory), or a new file in an existing writable directory.
/// @throws InvalidParameter naming the option, the path and the errno text.
inline void validate_output_path(const OutputPath& o) {
  if (o.path.empty()) throw InvalidParameter(o.option, "a file path or - (standard output)", "''");
  if (o.path == "-") return;
  const auto bad = [&](const std::string& why) {
    return InvalidParameter(o.option, "a writable file", "'" + o.path + "' (" + why + ")");
  };
  struct stat st {};
  if (::stat(o.path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw bad(std::strerror(EISDIR));
    if (::access(o.path.c_str(), W_OK) != 0) throw bad(std::strerror(errno));
    return;
  }
  if (errno != ENOENT) throw bad(std::strerror(errno));
  const std::string dir = detail::parent_directory(o.path);
  if (::stat(dir.c_str(), &st) != 0) throw bad(std::strerror(errno));
  if (!S_ISDIR(st.st_mode)) throw bad(std::strerror(ENOTDIR));
  if (::access(dir.c_str(), W_OK | X_OK) != 0) throw bad(std::string("directory: ") + std::strerror(errno));
}

/// Checks every output of a run before anything is opened: each path (validate_output_path), and no two
/// outputs on the same file or both on standard output (their rows would interleave).
/// @throws InvalidParameter naming the second option of a colliding pair.
inline void validate_outputs(const std::vector<OutputPath>& outs) {
  for (std::size_t i = 0; i < outs.size(); ++i) {
    validate_output_path(outs[i]);
    const std::string id = outs[i].path == "-" ? "-" : detail::output_identity(outs[i].path);
    if (id.empty()) continue;
    for (std::size_t j = 0; j < i; ++j) {
      const std::string other = outs[j].path == "-" ? "-" : detail::output_identity(outs[j].path);
      if (other == id)
        throw InvalidParameter(outs[i].option,
                               "an output of its own (--" + outs[j].option + " already writes " +
                                   (id == "-" ? std::string("to standard output") : "'" + outs[j].path + "'") + ")",
                               "'" + outs[i].path + "'");
    }
  }
}

/// Removes a regular file left at `path` by an earlier run (the summary of a run that then fails must not be
/// the previous run's). @throws IoError when it exists and cannot be removed.
inline void remove_previous_output(const std::string& path) {
  struct stat st {};
  if (path.empty() || path == "-" || ::lstat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return;
  if (::unlink(path.c_str()) != 0 && errno != ENOENT) throw IoError(path, "removing the previous", errno);
}

namespace detail {

/// Writes all of [data, data + size) to fd, retrying on EINTR. Returns 0, or the errno of the failure
/// (`written` says how far it got).
inline int write_all(int fd, const char* data, std::size_t size, std::size_t& written) {
  written = 0;
  while (written < size) {
    const ssize_t n = ::write(fd, data + written, size - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;
    written += static_cast<std::size_t>(n);
  }
  return 0;
}

}  // namespace detail

/// FNV-1a (64 bit) of `data`, continuing from `h`: the hash a checkpoint keeps of an output's prefix.
inline constexpr std::uint64_t kFnvOffset = 14695981039346656037ull;
inline std::uint64_t fnv1a(std::uint64_t h, std::string_view data) {
  for (const unsigned char c : data) h = (h ^ c) * 1099511628211ull;
  return h;
}

/// How far an output had come at a checkpoint: its bytes (whole records), records, and the FNV-1a of those bytes.
struct OutputMark {
  std::uint64_t bytes = 0, records = 0, hash = kFnvOffset;
};

/// Checks that the file at `path` begins with the prefix `m` records (at least m.bytes long, those bytes hashing
/// to m.hash). Returns "" or what differs, naming the file.
inline std::string check_prefix(const std::string& path, const OutputMark& m) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return "'" + path + "' cannot be read: " + std::strerror(errno);
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return "'" + path + "' is not a regular file";
  }
  if (static_cast<std::uint64_t>(st.st_size) < m.bytes) {
    ::close(fd);
    return "'" + path + "' is shorter (" + std::to_string(st.st_size) + " bytes) than at the checkpoint (" +
           std::to_string(m.bytes) + " bytes)";
  }
  std::uint64_t h = kFnvOffset, left = m.bytes;
  std::vector<char> buf(1 << 16);
  while (left > 0) {
    const ssize_t n = ::read(fd, buf.data(), static_cast<std::size_t>(std::min<std::uint64_t>(left, buf.size())));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      return "'" + path + "' cannot be read back";
    }
    h = fnv1a(h, std::string_view(buf.data(), static_cast<std::size_t>(n)));
    left -= static_cast<std::uint64_t>(n);
  }
  ::close(fd);
  if (h != m.hash)
    return "'" + path + "' differs in its first " + std::to_string(m.bytes) + " bytes from what the run had written";
  return {};
}

/// An output file of whole records (CSV rows, NMEA sentences). Not opened until its first block is written
/// (or close()), so a run that fails before its first record leaves an existing file as it was. Records are
/// buffered and written in blocks of whole records: the first at once, then at least once a second while records
/// come; a write that
/// fails part-way is rolled back to the last whole record it wrote (a regular file is truncated there; a pipe
/// or a terminal cannot be), so the file holds whole records only. Every write and the close are checked
/// (IoError). Not thread-safe. Under a capturing run context (cli/run_context.hpp) nothing is opened or written:
/// the header and the last record of "-" (the main output) are kept in the context, the other records discarded
/// or, where the context keeps records, kept there as text (a CSV's rows are kept by cli/csv.hpp as numbers).
class RecordFile {
 public:
  explicit RecordFile(std::string path)
      : path_(std::move(path)), exceptions_(std::uncaught_exceptions()), context_(current_run_context()) {
    if (context_ && context_->keep_records) kept_ = &context_->outputs[path_];
  }
  RecordFile(const RecordFile&) = delete;
  RecordFile& operator=(const RecordFile&) = delete;
  /// Without close(): writes what is buffered (unless the scope is left by an exception before any record
  /// was added: the file is then not even opened); an error is recorded for main (pending_io_error).
  ~RecordFile() {
    if (closed_ || failed_) return;
    if (std::uncaught_exceptions() > exceptions_ && records_ == 0 && fd_ < 0) return;
    try {
      close();
    } catch (const std::exception& e) {
      record_io_error(e.what());
    }
  }

  /// A header (a CSV's column names): written first, not counted as a record.
  void preamble(std::string_view text) {
    if (context_) {
      if (path_ == "-") context_->header.assign(text);
      if (kept_) kept_->text.assign(text);
      return;
    }
    buffer_.append(text);
  }
  /// Appends one whole record (with its line end).
  void append(std::string_view record) {
    if (context_) {
      if (path_ == "-") context_->last_record.assign(record);
      if (kept_) kept_->text.append(record);
      ++records_;
      return;
    }
    buffer_.append(record);
    ++records_;
    // the first record at once (a run shows its header and first row however slow its next one), then a
    // clock read per record (tens of ns, against hundreds to format a row): slow runs' rows reach the file
    if (records_ == 1 || buffer_.size() >= kBlock ||
        std::chrono::steady_clock::now() - last_flush_ >= std::chrono::seconds(1))
      flush();
  }
  /// Writes the buffered records. @throws IoError (the file keeps its whole records).
  void flush() {
    if (context_) return;
    last_flush_ = std::chrono::steady_clock::now();
    if (failed_) throw IoError(path_, "writing", EIO);
    if (buffer_.empty() && fd_ >= 0) return;
    open();
    std::size_t written = 0;
    const int err = detail::write_all(fd_, buffer_.data(), buffer_.size(), written);
    if (err != 0) {
      failed_ = true;
      // roll back the part of a record that did reach the file (a file-size limit, a full disk): the file
      // ends with the last whole record written
      if (written > 0 && owned_) {
        const auto nl = std::string_view(buffer_.data(), written).rfind('\n');
        const std::size_t keep = nl == std::string_view::npos ? 0 : nl + 1;
        if (::ftruncate(fd_, static_cast<off_t>(committed_ + keep)) == 0) committed_ += keep;
      }
      if (owned_) ::close(fd_);
      fd_ = -1;
      throw IoError(path_, "writing", err);
    }
    committed_ += written;
    if (hashing_) hash_ = fnv1a(hash_, buffer_);
    buffer_.clear();
  }
  /// Writes what is buffered and closes the file. @throws IoError.
  void close() {
    if (closed_) return;
    flush();
    closed_ = true;
    if (context_) return;
    if (owned_) {
      const int fd = fd_;
      fd_ = -1;
      if (::close(fd) != 0) throw IoError(path_, "closing", errno);
    }
  }
  long records() const { return records_; }
  const std::string& path() const { return path_; }

  /// Checkpoints: from now on the bytes written are hashed (call before the first record), so mark() can say
  /// what the file holds.
  void track_prefix() { hashing_ = true; }
  /// Writes the buffered records and returns how far the file has come. @throws IoError.
  OutputMark mark() {
    flush();
    return {committed_, static_cast<std::uint64_t>(records_), hash_};
  }
  /// Resuming: continues the file a checkpoint marked (check_prefix passed): it is cut back to m.bytes (the records
  /// written after the checkpoint are written again) and appended to; the header is not written again.
  /// @throws IoError naming the file.
  void resume_at(const OutputMark& m) {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd_ < 0) {
      failed_ = true;
      throw IoError(path_, "opening", errno);
    }
    owned_ = true;
    if (::ftruncate(fd_, static_cast<off_t>(m.bytes)) != 0 || ::lseek(fd_, 0, SEEK_END) < 0) {
      failed_ = true;
      throw IoError(path_, "cutting back", errno);
    }
    buffer_.clear();  // the header, already in the file
    committed_ = m.bytes;
    records_ = static_cast<long>(m.records);
    hash_ = m.hash;
    hashing_ = true;
  }

 private:
  void open() {
    if (fd_ >= 0) return;
    if (path_ == "-") {
      fd_ = STDOUT_FILENO;
      return;
    }
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      failed_ = true;
      throw IoError(path_, "opening", errno);
    }
    owned_ = true;
  }
  static constexpr std::size_t kBlock = 1 << 16;
  std::string path_;
  std::string buffer_;
  int fd_ = -1;
  bool owned_ = false, closed_ = false, failed_ = false;
  long records_ = 0;
  std::size_t committed_ = 0;
  bool hashing_ = false;
  std::uint64_t hash_ = kFnvOffset;
  int exceptions_;
  RunContext* context_;
  CapturedOutput* kept_ = nullptr;
  std::chrono::steady_clock::time_point last_flush_ = std::chrono::steady_clock::now();
};

/// Replaces the file at `path` by `content` atomically: a temporary file in the same directory, written and
/// closed (both checked), then renamed over it, so a reader sees the old file or the whole new one and a
/// failed write leaves no file behind. "-" writes to standard output; an existing non-regular file (a device
/// such as /dev/null) is written in place. @throws IoError naming the path.
inline void write_file_atomically(const std::string& path, const std::string& content) {
  std::size_t written = 0;
  struct stat st {};
  if (path == "-" || (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))) {
    const int fd = path == "-" ? STDOUT_FILENO : ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) throw IoError(path, "opening", errno);
    const int err = detail::write_all(fd, content.data(), content.size(), written);
    if (err != 0) {
      if (fd != STDOUT_FILENO) ::close(fd);
      throw IoError(path, "writing", err);
    }
    if (fd != STDOUT_FILENO && ::close(fd) != 0) throw IoError(path, "closing", errno);
    return;
  }
  const std::filesystem::path p(path);
  std::string tmp = (p.parent_path().empty() ? std::filesystem::path(".") : p.parent_path()).string() + "/." +
                    p.filename().string() + ".tmp.XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) throw IoError(path, "creating a temporary file for", errno);
  const auto fail = [&](const char* doing, int err) {
    ::unlink(tmp.c_str());
    return IoError(path, doing, err);
  };
  (void)::fchmod(fd, 0644);
  if (const int err = detail::write_all(fd, content.data(), content.size(), written); err != 0) {
    ::close(fd);
    throw fail("writing", err);
  }
  if (::close(fd) != 0) throw fail("closing", errno);
  if (::rename(tmp.c_str(), path.c_str()) != 0) throw fail("renaming the temporary file to", errno);
}

}  // namespace gyro::cli
