// Tables of named columns (text or numbers, one value per row) and how dtraj
// writes them: CSV with a header row and the shortest round-trip text of
// each number, or HDF5 groups holding one 1-D dataset per column. The output
// tables (events, statistics) are built as ColumnTables so that both formats
// carry the same columns in the same order.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace dtraj {

class ColumnTable {
 public:
  struct Column {
    std::string name;
    bool is_text = false;
    std::vector<std::string> text;
    std::vector<double> numbers;
  };

  // Columns must all have the same length (std::logic_error otherwise).
  void AddText(std::string name, std::vector<std::string> values);
  void AddNumbers(std::string name, std::vector<double> values);

  const std::vector<Column>& columns() const { return columns_; }
  std::vector<std::string> names() const;
  std::size_t rows() const { return columns_.empty() ? 0 : Size(columns_.front()); }

 private:
  static std::size_t Size(const Column& c) { return c.is_text ? c.text.size() : c.numbers.size(); }
  void Check(const Column& c) const;
  std::vector<Column> columns_;
};

// Writes the header and the rows. Throws std::runtime_error, naming the
// column and row, for a text value holding a comma, a double quote or a line
// break (which would break the row).
void WriteCsv(std::ostream& os, const ColumnTable& t);
// The same into PATH, atomically (io/output_writers.hpp); errors name the path.
void WriteCsvFile(const std::string& path, const ColumnTable& t);

// An HDF5 file assembled in memory (HDF5's core driver), then written to
// disk atomically in one piece, so that an interrupted run leaves no
// half-written file. Groups list their datasets in creation order (tracked).
class Hdf5Builder {
 public:
  Hdf5Builder();
  ~Hdf5Builder();
  Hdf5Builder(const Hdf5Builder&) = delete;
  Hdf5Builder& operator=(const Hdf5Builder&) = delete;

  // Group `path` (parents must exist) with one dataset per column (64-bit
  // floats, text as variable-length UTF-8 strings) and a `columns`
  // attribute listing them in order.
  void AddTable(const std::string& path, const ColumnTable& t);
  void AddGroup(const std::string& path);
  // Attributes of an existing group ("/" is the root).
  void SetText(const std::string& path, const std::string& name, const std::string& value);
  void SetTexts(const std::string& path, const std::string& name, const std::vector<std::string>& values);
  void SetNumbers(const std::string& path, const std::string& name, const std::vector<double>& values);
  void SetCount(const std::string& path, const std::string& name, std::uint64_t value);
  void SetFlag(const std::string& path, const std::string& name, bool value);  // uint8 0/1

  // The file's bytes, and the file written to PATH (std::runtime_error naming it).
  std::vector<char> Image();
  void Write(const std::string& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A table written while a run streams its rows: CSV and/or HDF5 files
// (either path may be empty) under temporary names, rows appended batch by
// batch, renamed onto their names by Commit() (uncommitted, they are
// removed). The HDF5 file is on disk, not in memory: group `group` holds one
// extendible, chunked 1-D dataset per column (64-bit floats, text as
// variable-length UTF-8 strings) in creation order, and a `columns`
// attribute; memory is bounded by the batch appended, not the table.
class TableStream {
 public:
  // `layout` gives the column names and kinds (its rows are ignored).
  TableStream(const std::string& csv_path, const std::string& h5_path, const std::string& group,
              const ColumnTable& layout);
  ~TableStream();
  TableStream(const TableStream&) = delete;
  TableStream& operator=(const TableStream&) = delete;

  // Rows with the layout's columns, in order (std::logic_error otherwise);
  // CSV text is checked as WriteCsv does.
  void Append(const ColumnTable& rows);
  std::uint64_t rows() const { return rows_; }
  // attributes of the HDF5 group (no effect without an HDF5 file)
  void SetText(const std::string& name, const std::string& value);
  void SetCount(const std::string& name, std::uint64_t value);
  void SetFlag(const std::string& name, bool value);
  void SetTexts(const std::string& name, const std::vector<std::string>& values);
  void Commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::uint64_t rows_ = 0;
};

}  // namespace dtraj
