// csv.h: a streaming CSV reader and the test-data columns of DESIGN §4.
//
// The reader reads the file in large blocks, splits lines and fields in place
// (no quoting: gyrocal data never needs it) and parses numbers with
// fast_float. Lines starting with '#' and blank lines are skipped; the first
// other line is the header.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "calib/output_kind.h"

namespace gyrocal {

// The refusal of a data row that ends a log without its line end: what a
// copy cut short or a logger stopped mid-write leaves, its last field
// perhaps cut ("-10" of "-1042", a plausible sample). Every log reader's.
[[noreturn]] void ThrowRowWithoutLineEnd(const std::string& path, int64_t line);
// A rate no gyro gives, the readers' bound on a sample (1e300 in a field):
// far past a unit mix-up (deg/h read as rad/s is 3e11 deg/h at 360 deg/s),
// which the fit names with its factor.
inline constexpr double kBeyondAnyGyro_deg_h = 1e15;
// A time no log's clock gives, in any of its units (1e300 in a field; Unix
// time is 1.8e9 s, 1.8e18 ns): refused at its line by every log reader,
// naming it as written. A last row at 1e300 s was a note only, a pose 1e300
// s long, or a row dropped and stations cut again.
inline constexpr double kBeyondAnyClock = 1e19;
void RefuseTimeBeyondAnyClock(const std::string& path, int64_t line, double time, std::string_view as_written);

class CsvReader {
 public:
  // on_block, when set, sees every block of bytes read (e.g. to hash the
  // file in the same pass).
  explicit CsvReader(std::string path, std::function<void(const char*, size_t)> on_block = {});
  ~CsvReader();
  CsvReader(const CsvReader&) = delete;
  CsvReader& operator=(const CsvReader&) = delete;

  const std::string& path() const { return path_; }
  const std::vector<std::string>& header() const { return header_; }
  int Column(std::string_view name) const;  // -1 when absent
  // Comment lines seen before the header, without their trailing newline.
  const std::vector<std::string>& leading_comments() const { return leading_comments_; }

  // Advances to the next data row. Returns false at the end. Throws Error on
  // a row whose field count differs from the header's.
  bool Next();
  std::string_view Field(int i) const { return fields_[i]; }
  // The field as a finite number; Error naming line and column otherwise.
  double Number(int i) const;

  int64_t line() const { return line_; }
  std::string_view Line() const { return line_text_; }
  // Comment lines met since the previous data row (they are skipped by Next).
  const std::vector<std::string>& comments() const { return comments_; }
  int64_t bytes_read() const { return bytes_consumed_; }

 private:
  // The fast paths and range reading are DataReader's alone.
  friend class DataReader;
  // The data rows in the byte range [begin, end) of a file whose header
  // `whole` has read: for reading parts of one file in parallel. begin and
  // end must be at line starts; line() then counts from the range's start.
  CsvReader(const CsvReader& whole, int64_t begin, int64_t end);
  // Goes on with another range [begin, end) of the same file, as the range
  // constructor would start it (keeping the buffers).
  void Restart(int64_t begin, int64_t end);
  // The fast path for a few columns of each row: column -> (numeric slot)
  // or (text slot), the others skipped without splitting. Numbers come out
  // finite; any row the fast path doubts (a '+', spaces, a bad or missing
  // field) is re-read by Next()'s path, so the errors are the same.
  struct Columns {
    std::vector<int> numeric, text;  // column indices
  };
  bool NextColumns(const Columns& want, double* numbers, std::string_view* texts);

  // The fast path for long runs of plain rows: reads up to `max` rows,
  // column numeric[k] of row i into out[k][i], while each row is one that
  // NextColumns would read without doubt, its column `increasing` (an index
  // into numeric, or -1) is above the row before's (*last, updated), and
  // its column `same_text` (or -1) reads `text`. Stops before the first row
  // that is not so and returns the rows read: 0 means the next row needs
  // NextColumns (which gives the same values and errors).
  struct PlainRows {
    std::vector<int> numeric;
    int increasing = -1;
    int same_text = -1;
  };
  size_t NextPlainRows(const PlainRows& spec, double* const* out, double* last, std::string_view text, size_t max);
  bool NextLine(std::string_view* out);
  void RefuseCutLastRow(std::string_view line) const;
  void Reserve(size_t usable);  // buffer of `usable` bytes plus read-ahead room
  void IndexDelimiters();
  bool FastRow(double* numbers, std::string_view* texts);
  template <typename OnField>
  size_t PlainRowAt(size_t pos, size_t di, const OnField& field) const;
  // Moves past `rows` rows ending before `next`, the last of them from last_row.
  void ConsumeRows(size_t next, size_t last_row, int64_t rows);
  bool EnsureIndex();  // the delimiter index covers the row at begin_
  void Split(std::string_view line);
  // Owns the file descriptor, so a constructor that throws after opening
  // (an empty file, a bad header) still closes it.
  struct Fd {
    int fd = -1;
    Fd() = default;
    Fd(const Fd&) = delete;
    Fd& operator=(const Fd&) = delete;
    ~Fd();
  };
  std::string path_;
  std::function<void(const char*, size_t)> on_block_;
  Fd file_;
  int& fd_ = file_.fd;
  int64_t offset_ = 0;                 // file position of the next read
  int64_t end_offset_ = -1;            // -1: to the end of the file
  std::vector<char> buf_;
  size_t cap_ = 0;  // usable bytes of buf_ (the rest is read-ahead room)
  // Offsets in buf_ of the ',' and '\n' from begin_ on (valid until the
  // buffer moves), and the next one to use.
  std::unique_ptr<uint32_t[]> delim_;
  size_t delim_room_ = 0, delim_n_ = 0;
  size_t di_ = 0;
  bool index_valid_ = false;
  // The data start kFront bytes into buf_: the number parser may read up
  // to kDecimalReadBehind bytes before a field.
  size_t begin_ = kFront, end_ = kFront;
  static constexpr size_t kFront = 16;
  bool eof_ = false;
  int64_t line_ = 0;
  int64_t bytes_consumed_ = 0;
  std::vector<std::string> header_;
  std::vector<std::string> leading_comments_;
  std::vector<std::string_view> fields_;
  std::vector<int8_t> kind_;   // per column, bits: 1 number, 2 text (for NextColumns)
  std::vector<int> num_slot_, text_slot_;
  const Columns* kind_for_ = nullptr;
  std::vector<int> plain_slot_;  // per column for NextPlainRows: slot, -1 skipped, -2 the text
  const PlainRows* plain_for_ = nullptr;
  bool SkipToDataLine(std::string_view* line);
  std::vector<std::string> comments_;
  std::string_view line_text_;
};

// The columns of a gyro data file (DESIGN §4), found by header name.
struct DataColumns {
  int time = -1;
  int output = -1;
  OutputKind output_kind = OutputKind::kRateDegH;
  int temp = -1;
  int station = -1;
  int table_rate = -1;
  int temp_chamber = -1;  // temp_chamber_C: the chamber's, beside the gyro's temp_C
};
// A UTF-8 byte order mark (spreadsheet exports write one) leading the
// file's first line is no part of the first column's name: it is dropped.
inline void DropByteOrderMark(std::string_view* first_line) {
  if (first_line->substr(0, 3) == "\xEF\xBB\xBF") first_line->remove_prefix(3);
}

// Throws Error naming the file for a missing time_s, no output column, or
// more than one. With an axis ("x", "y", "z": one gyro of a triad's data)
// the output is that gyro's column (rate_x_deg_s, dtheta_x_deg, pulses_x,
// ...) and the temperature its temp_x_C where the file has one, else temp_C.
DataColumns FindDataColumns(const CsvReader& reader, const std::string& axis = "");
// An output column's name for one gyro of a triad ("" = the single gyro's).
std::string AxisColumn(const std::string& column, const std::string& axis);

// One row of gyro data, checked: finite numbers, time strictly increasing.
struct DataRow {
  double time_s = 0;
  double output = 0;          // in the file's output unit
  double temp_C = 0;          // valid when the file has temp_C
  double table_rate_deg_s = 0;  // valid when the file has table_rate_deg_s
  double temp_chamber_C = 0;    // valid when the file has temp_chamber_C
  std::string_view station;   // empty without a station column
  std::string_view output_text;  // the output field as written
  size_t output_offset = 0;      // where that field starts in the row's line (CsvReader::Line)
};

// Gyro data CSV reader (DESIGN §4) over CsvReader.
class DataReader {
 public:
  explicit DataReader(const std::string& path, std::function<void(const char*, size_t)> on_block = {},
                      const std::string& axis = "")
      : csv_(path, std::move(on_block)), columns_(FindDataColumns(csv_, axis)) {
    Plan();
  }
  const DataColumns& columns() const { return columns_; }
  const CsvReader& csv() const { return csv_; }
  // False at the end; throws Error with file and line on a bad row.
  bool Next(DataRow* row);
 protected:
  // The batch and range reading of DataBatchReader (io/data_batch_reader.h).
  // Up to max further rows of time and output at once, while they are plain
  // and (with a station column) of `station`: the same values Next gives.
  // 0 means: take the next row with Next (it may be the end, another
  // station, or a row Next reports).
  size_t NextBatch(double* time_s, double* output, std::string_view station, size_t max);
  // A byte range of the same file (see CsvReader's range constructor).
  DataReader(const DataReader& whole, int64_t begin, int64_t end)
      : csv_(whole.csv_, begin, end), columns_(whole.columns_) {
    Plan();
  }
  // Goes on with another byte range of the file (see CsvReader::Restart).
  void Restart(int64_t begin, int64_t end) {
    csv_.Restart(begin, end);
    have_prev_ = false;
  }

 private:
  // The columns Next may read from a row, in slot order: numbers first the
  // time and output, then those of them the file has; texts the output and
  // time as written, then the station. The row buffers are sized from these.
  static constexpr const char* kNumberColumns[] = {"time_s", "<output>", "temp_C", "table_rate_deg_s",
                                                   "temp_chamber_C"};
  static constexpr const char* kTextColumns[] = {"<output>", "time_s", "station"};
  static constexpr size_t kMaxNumbers = sizeof(kNumberColumns) / sizeof(kNumberColumns[0]);
  static constexpr size_t kMaxTexts = sizeof(kTextColumns) / sizeof(kTextColumns[0]);
  void Plan();  // the columns NextColumns reads
  CsvReader csv_;
  DataColumns columns_;
  CsvReader::Columns want_;
  CsvReader::PlainRows plain_;
  std::vector<double> scratch_;  // NextBatch's other numeric columns
  int slot_temp_ = -1, slot_table_ = -1, slot_chamber_ = -1, slot_station_ = -1;
  bool have_prev_ = false;
  double prev_time_s_ = 0;
};

}  // namespace gyrocal
