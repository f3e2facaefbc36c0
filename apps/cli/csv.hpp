#pragma once
// Streaming CSV output for long runs: a header row, numbers at full precision (max_digits10), and only
// whole rows ever reach the file, so a run that fails or is interrupted leaves a valid CSV. The file is
// a RecordFile (cli/output.hpp): opened at its first block (a run refused before its first row leaves an
// existing file untouched), flushed by whole rows at least once a second, every write and close checked.
// Under a capturing run context (cli/run_context.hpp) only the last row is formatted: the others would be
// discarded anyway (a sweep's point), and formatting them would cost a long run's point several per cent; a
// context that keeps records gets every row as the doubles passed here, unformatted.

#include <charconv>
#include <exception>
#include <initializer_list>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cli/output.hpp"
#include "gyro/errors.hpp"

namespace gyro::cli {

/// A text field of a CSV row: quoted when it holds a comma or a quote (a line end becomes a space: one row a line).
inline std::string csv_field(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// The status and message of a row whose point failed, as `gyro sweep` writes them (docs/sweep.md): bad_input
/// (gyro::InvalidParameter), solver_failure (gyro::SolverError), io_error (IoError) or error (anything else),
/// with the exception's text. A point that succeeded is "ok" with an empty message.
inline std::pair<std::string, std::string> failure_status(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const gyro::InvalidParameter& x) {
    return {"bad_input", x.what()};
  } catch (const gyro::SolverError& x) {
    return {"solver_failure", x.what()};
  } catch (const IoError& x) {
    return {"io_error", x.what()};
  } catch (const std::exception& x) {
    return {"error", x.what()};
  } catch (...) {
    return {"error", "an unknown exception"};
  }
}

class CsvWriter {
 public:
  /// The CSV at `path` ("-" = standard output) with its header row; nothing is opened yet (the path was
  /// checked by main, see cli/output.hpp). `option_name` is kept for the old callers' sake.
  CsvWriter(const std::string& path, std::vector<std::string> columns, std::string option_name = "out")
      : columns_(std::move(columns)), file_(path), context_(current_run_context()) {
    (void)option_name;
    if (context_ && context_->keep_records) {
      kept_ = &context_->outputs[path];
      kept_->columns = columns_;
      kept_->values.clear();
      kept_->fields.clear();
    }
    std::string header;
    for (std::size_t i = 0; i < columns_.size(); ++i) header += (i ? "," : "") + columns_[i];
    header += '\n';
    file_.preamble(header);
  }
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  ~CsvWriter() { emit_last(); }

  void row(std::initializer_list<double> values) { row(std::span<const double>(values.begin(), values.size())); }
  void row(const std::vector<double>& values) { row(std::span<const double>(values)); }
  /// Appends one row; it reaches the file whole (buffered, written in blocks of whole rows).
  void row(std::span<const double> values) { row(values, {}); }
  /// Appends one row of numbers followed by text fields (the last columns: a status and its message).
  void row(std::span<const double> values, std::span<const std::string> fields) {
    if (values.size() + fields.size() != columns_.size())
      throw std::logic_error("CsvWriter: row of " + std::to_string(values.size() + fields.size()) + " values for " +
                             std::to_string(columns_.size()) + " columns");
    if (context_) {
      if (kept_) {
        kept_->values.insert(kept_->values.end(), values.begin(), values.end());
        kept_->text_columns = fields.size();
        for (const auto& f : fields) kept_->fields.push_back(f);
      }
      last_.assign(values.begin(), values.end());
      last_fields_.clear();  // (an empty span may hold a null pointer: no assign from it)
      for (const auto& f : fields) last_fields_.push_back(f);
      ++captured_;
      return;
    }
    append(values, fields);
  }
  /// Writes the buffered rows. @throws IoError naming the file.
  void flush() {
    emit_last();
    file_.flush();
  }
  /// Writes the buffered rows and closes the file, both checked. @throws IoError naming the file.
  void close() {
    emit_last();
    file_.close();
  }
  long rows() const { return context_ ? captured_ : file_.records(); }
  const std::string& path() const { return file_.path(); }
  /// Checkpoints (cli/checkpoint.hpp): RecordFile::track_prefix, mark and resume_at.
  void track_prefix() { file_.track_prefix(); }
  OutputMark mark() { return file_.mark(); }
  void resume_at(const OutputMark& m) { file_.resume_at(m); }
  std::size_t columns() const { return columns_.size(); }

 private:
  void append(std::span<const double> values, std::span<const std::string> fields) {
    line_.clear();
    char num[32];
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (i) line_ += ',';
      const auto r = std::to_chars(num, num + sizeof num, values[i], std::chars_format::general,
                                   std::numeric_limits<double>::max_digits10);
      line_.append(num, r.ptr);
    }
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (i || !values.empty()) line_ += ',';
      line_ += csv_field(fields[i]);
    }
    line_ += '\n';
    file_.append(line_);
  }
  /// Under a capturing context: the last row, once, for the context.
  void emit_last() {
    if (!context_ || (last_.empty() && last_fields_.empty())) return;
    append(last_, last_fields_);
    last_.clear();
    last_fields_.clear();
  }
  std::vector<std::string> columns_;
  RecordFile file_;
  std::string line_;
  RunContext* context_;
  CapturedOutput* kept_ = nullptr;  ///< where a context that keeps records keeps this CSV's rows
  std::vector<double> last_;
  std::vector<std::string> last_fields_;
  long captured_ = 0;
};

}  // namespace gyro::cli
