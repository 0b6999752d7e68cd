#include "io/column_table.hpp"

#include <hdf5.h>

#include <atomic>
#include <ostream>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/hdf5_util.hpp"
#include "io/output_writers.hpp"

namespace dtraj {

// --- the table ---------------------------------------------------------------------

void ColumnTable::Check(const Column& c) const {
  if (!columns_.empty() && Size(c) != rows())
    throw std::logic_error("column '" + c.name + "' has " + std::to_string(Size(c)) + " rows, the table " +
                           std::to_string(rows()));
}

void ColumnTable::AddText(std::string name, std::vector<std::string> values) {
  Column c{std::move(name), true, std::move(values), {}};
  Check(c);
  columns_.push_back(std::move(c));
}

void ColumnTable::AddNumbers(std::string name, std::vector<double> values) {
  Column c{std::move(name), false, {}, std::move(values)};
  Check(c);
  columns_.push_back(std::move(c));
}

std::vector<std::string> ColumnTable::names() const {
  std::vector<std::string> v;
  for (const Column& c : columns_) v.push_back(c.name);
  return v;
}

// --- CSV -----------------------------------------------------------------------------

namespace {

void CheckCsvText(const ColumnTable& t) {
  for (const ColumnTable::Column& c : t.columns()) {
    if (!c.is_text) continue;
    for (std::size_t r = 0; r < c.text.size(); ++r)
      if (c.text[r].find_first_of(",\"\r\n") != std::string::npos)
        throw std::runtime_error("column '" + c.name + "', row " + std::to_string(r + 1) + ": '" + c.text[r] +
                                 "' holds a comma, a double quote or a line break (not allowed in CSV)");
  }
}

void WriteHeader(std::ostream& os, const ColumnTable& t) {
  std::string line;
  for (const ColumnTable::Column& c : t.columns()) {
    if (!line.empty()) line.push_back(',');
    line += c.name;
  }
  line.push_back('\n');
  os << line;
}

void WriteBody(std::ostream& os, const ColumnTable& t) {
  std::string line;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    line.clear();
    for (std::size_t i = 0; i < t.columns().size(); ++i) {
      const ColumnTable::Column& c = t.columns()[i];
      if (i > 0) line.push_back(',');
      line += c.is_text ? c.text[r] : FormatNumber(c.numbers[r]);
    }
    line.push_back('\n');
    os << line;
  }
}

void WriteRows(std::ostream& os, const ColumnTable& t) {
  WriteHeader(os, t);
  WriteBody(os, t);
}

}  // namespace

void WriteCsv(std::ostream& os, const ColumnTable& t) {
  CheckCsvText(t);
  WriteRows(os, t);
}

void WriteCsvFile(const std::string& path, const ColumnTable& t) {
  try {
    CheckCsvText(t);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  WriteFileAtomically(path, [&](std::ostream& os) { WriteRows(os, t); });
}

// --- HDF5 ----------------------------------------------------------------------------

namespace {

hid_t Checked(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: cannot " + what + ": " + h5::ErrorStackText());
  return id;
}
void CheckedRc(herr_t rc, const std::string& what) { Checked(static_cast<hid_t>(rc), what); }

h5::Id StringType() {
  h5::Id t(Checked(H5Tcopy(H5T_C_S1), "copy the string type"), H5Tclose);
  CheckedRc(H5Tset_size(t.get(), H5T_VARIABLE), "make a variable-length string type");
  CheckedRc(H5Tset_cset(t.get(), H5T_CSET_UTF8), "make a UTF-8 string type");
  return t;
}

std::vector<const char*> Pointers(const std::vector<std::string>& v) {
  std::vector<const char*> p;
  p.reserve(v.size());
  for (const std::string& s : v) p.push_back(s.c_str());
  return p;
}

}  // namespace

struct Hdf5Builder::Impl {
  h5::Id file;

  h5::Id Open(const std::string& path) const {
    return h5::Id(Checked(H5Oopen(file.get(), path.c_str(), H5P_DEFAULT), "open " + path), H5Oclose);
  }
};

Hdf5Builder::Hdf5Builder() : impl_(std::make_unique<Impl>()) {
  h5::QuietLibrary();
  const h5::Id fapl(Checked(H5Pcreate(H5P_FILE_ACCESS), "create a property list"), H5Pclose);
  CheckedRc(H5Pset_fapl_core(fapl.get(), 1 << 20, 0), "select the in-memory driver");
  // HDF5 refuses to create a file of a name it has open: one name per builder
  static std::atomic<std::uint64_t> serial{0};
  const std::string name = "dtraj_image_" + std::to_string(serial++) + ".h5";
  const h5::Id fcpl = h5::write::UntimedCreation(H5P_FILE_CREATE);
  impl_->file = h5::Id(Checked(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), "create the file"),
                       H5Fclose);
}

Hdf5Builder::~Hdf5Builder() = default;

void Hdf5Builder::AddGroup(const std::string& path) {
  const h5::Id gcpl = h5::write::UntimedCreation(H5P_GROUP_CREATE);
  CheckedRc(H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
            "track the creation order");
  const h5::Id g(Checked(H5Gcreate2(impl_->file.get(), path.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT),
                         "create group " + path),
                 H5Gclose);
}

void Hdf5Builder::AddTable(const std::string& path, const ColumnTable& t) {
  AddGroup(path);
  const h5::Id g = impl_->Open(path);
  for (const ColumnTable::Column& c : t.columns()) {
    if (c.is_text) {
      const h5::Id type = StringType();
      const std::vector<const char*> p = Pointers(c.text);
      h5::write::Dataset(g.get(), c.name, type.get(), type.get(), p.size(), p.data());
    } else {
      h5::write::Dataset(g.get(), c.name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, c.numbers.size(), c.numbers.data());
    }
  }
  SetTexts(path, "columns", t.names());
}

void Hdf5Builder::SetText(const std::string& path, const std::string& name, const std::string& value) {
  const h5::Id obj = impl_->Open(path);
  const h5::Id type = StringType();
  const h5::Id space(Checked(H5Screate(H5S_SCALAR), "create a dataspace"), H5Sclose);
  const h5::Id a(Checked(H5Acreate2(obj.get(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                         "create attribute " + name),
                 H5Aclose);
  const char* p = value.c_str();
  CheckedRc(H5Awrite(a.get(), type.get(), &p), "write attribute " + name);
}

void Hdf5Builder::SetTexts(const std::string& path, const std::string& name, const std::vector<std::string>& values) {
  const h5::Id obj = impl_->Open(path);
  const h5::Id type = StringType();
  const std::vector<const char*> p = Pointers(values);
  const char* none = nullptr;  // H5Awrite wants a buffer even for no elements
  h5::write::Attribute(obj.get(), name, type.get(), type.get(), p.size(), p.empty() ? &none : p.data());
}

void Hdf5Builder::SetNumbers(const std::string& path, const std::string& name, const std::vector<double>& values) {
  const h5::Id obj = impl_->Open(path);
  const double none = 0;
  h5::write::Attribute(obj.get(), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.size(),
                       values.empty() ? &none : values.data());
}

void Hdf5Builder::SetCount(const std::string& path, const std::string& name, std::uint64_t value) {
  const h5::Id obj = impl_->Open(path);
  h5::write::Attribute(obj.get(), name, H5T_STD_U64LE, H5T_NATIVE_UINT64, 1, &value);
}

void Hdf5Builder::SetFlag(const std::string& path, const std::string& name, bool value) {
  const h5::Id obj = impl_->Open(path);
  const h5::Id space(Checked(H5Screate(H5S_SCALAR), "create a dataspace"), H5Sclose);
  const h5::Id a(Checked(H5Acreate2(obj.get(), name.c_str(), H5T_STD_U8LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                         "create attribute " + name),
                 H5Aclose);
  const unsigned char v = value ? 1 : 0;
  CheckedRc(H5Awrite(a.get(), H5T_NATIVE_UCHAR, &v), "write attribute " + name);
}

std::vector<char> Hdf5Builder::Image() {
  CheckedRc(H5Fflush(impl_->file.get(), H5F_SCOPE_GLOBAL), "flush the file");
  const ssize_t n = H5Fget_file_image(impl_->file.get(), nullptr, 0);
  if (n < 0) Checked(static_cast<hid_t>(n), "take the file image");
  std::vector<char> image(static_cast<std::size_t>(n));
  Checked(static_cast<hid_t>(H5Fget_file_image(impl_->file.get(), image.data(), image.size())), "take the file image");
  return image;
}

void Hdf5Builder::Write(const std::string& path) {
  std::vector<char> image;
  try {
    image = Image();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  WriteFileAtomically(path, [&](std::ostream& os) { os.write(image.data(), static_cast<std::streamsize>(image.size())); });
}



// --- streamed tables ---------------------------------------------------------------

// Rows reach the HDF5 file a whole chunk at a time (the rest at Commit), so
// that its bytes depend on the rows only, not on how they were batched: a
// run merged from shards writes the single run's file.
constexpr hsize_t kStreamChunkRows = 4096;

struct TableStream::Impl {
  std::vector<std::string> names;
  std::vector<bool> is_text;
  std::unique_ptr<AtomicFile> csv, h5;
  h5::Id file, group;
  std::vector<h5::Id> datasets;
  std::vector<std::vector<std::string>> text_rows;  // per column: rows not yet written
  std::vector<std::vector<double>> number_rows;
  hsize_t buffered = 0, written = 0;

  // Writes the first n buffered rows after the `written` ones.
  void WriteBuffered(hsize_t n) {
    if (n == 0) return;
    const hsize_t start = written, total = written + n;
    const h5::Id text = StringType();
    const h5::Id mem(Checked(H5Screate_simple(1, &n, nullptr), "create a dataspace"), H5Sclose);
    for (std::size_t i = 0; i < datasets.size(); ++i) {
      const hid_t d = datasets[i].get();
      CheckedRc(H5Dset_extent(d, &total), "extend dataset " + names[i]);
      const h5::Id file_space(Checked(H5Dget_space(d), "get a dataspace"), H5Sclose);
      CheckedRc(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &start, nullptr, &n, nullptr), "select rows");
      if (is_text[i]) {
        std::vector<std::string>& col = text_rows[i];
        std::vector<const char*> p;
        for (hsize_t r = 0; r < n; ++r) p.push_back(col[r].c_str());
        CheckedRc(H5Dwrite(d, text.get(), mem.get(), file_space.get(), H5P_DEFAULT, p.data()), "write " + names[i]);
        col.erase(col.begin(), col.begin() + static_cast<std::ptrdiff_t>(n));
      } else {
        std::vector<double>& col = number_rows[i];
        CheckedRc(H5Dwrite(d, H5T_NATIVE_DOUBLE, mem.get(), file_space.get(), H5P_DEFAULT, col.data()),
                  "write " + names[i]);
        col.erase(col.begin(), col.begin() + static_cast<std::ptrdiff_t>(n));
      }
    }
    written = total;
    buffered -= n;
  }

  void Attribute(const std::string& name, hid_t file_type, hid_t mem_type, const void* value) {
    const h5::Id space(Checked(H5Screate(H5S_SCALAR), "create a dataspace"), H5Sclose);
    const h5::Id a(Checked(H5Acreate2(group.get(), name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                           "create attribute " + name),
                   H5Aclose);
    CheckedRc(H5Awrite(a.get(), mem_type, value), "write attribute " + name);
  }
};

TableStream::TableStream(const std::string& csv_path, const std::string& h5_path, const std::string& group,
                         const ColumnTable& layout)
    : impl_(std::make_unique<Impl>()) {
  for (const ColumnTable::Column& c : layout.columns()) {
    impl_->names.push_back(c.name);
    impl_->is_text.push_back(c.is_text);
  }
  impl_->text_rows.resize(impl_->names.size());
  impl_->number_rows.resize(impl_->names.size());
  if (!csv_path.empty()) {
    impl_->csv = std::make_unique<AtomicFile>(csv_path);
    WriteHeader(impl_->csv->stream(), layout);
  }
  if (h5_path.empty()) return;
  try {
    h5::QuietLibrary();
    impl_->h5 = std::make_unique<AtomicFile>(h5_path);
    const h5::Id fcpl = h5::write::UntimedCreation(H5P_FILE_CREATE);
    impl_->file = h5::Id(Checked(H5Fcreate(impl_->h5->temp_path().c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT),
                                 "create the file"),
                         H5Fclose);
    const h5::Id gcpl = h5::write::UntimedCreation(H5P_GROUP_CREATE);
    CheckedRc(H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
              "track the creation order");
    impl_->group = h5::Id(Checked(H5Gcreate2(impl_->file.get(), group.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT),
                                  "create group " + group),
                          H5Gclose);
    const hsize_t zero = 0, unlimited = H5S_UNLIMITED, chunk = kStreamChunkRows;
    const h5::Id space(Checked(H5Screate_simple(1, &zero, &unlimited), "create a dataspace"), H5Sclose);
    const h5::Id dcpl = h5::write::UntimedCreation(H5P_DATASET_CREATE);
    CheckedRc(H5Pset_chunk(dcpl.get(), 1, &chunk), "set the chunk size");
    const h5::Id text = StringType();
    for (std::size_t i = 0; i < impl_->names.size(); ++i) {
      const hid_t type = impl_->is_text[i] ? text.get() : H5T_IEEE_F64LE;
      impl_->datasets.emplace_back(Checked(H5Dcreate2(impl_->group.get(), impl_->names[i].c_str(), type, space.get(),
                                                      H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                                           "create dataset " + impl_->names[i]),
                                   H5Dclose);
    }
    const std::vector<const char*> p = Pointers(impl_->names);
    const char* none = nullptr;
    h5::write::Attribute(impl_->group.get(), "columns", text.get(), text.get(), p.size(), p.empty() ? &none : p.data());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(h5_path + ": " + e.what());
  }
}

TableStream::~TableStream() {
  // HDF5 ids close before the temporary files are removed
  if (impl_) {
    impl_->datasets.clear();
    impl_->group = h5::Id();
    impl_->file = h5::Id();
  }
}

void TableStream::Append(const ColumnTable& t) {
  if (t.columns().size() != impl_->names.size()) throw std::logic_error("TableStream: the rows' columns differ");
  for (std::size_t i = 0; i < t.columns().size(); ++i) {
    if (t.columns()[i].name != impl_->names[i] || t.columns()[i].is_text != impl_->is_text[i]) {
      throw std::logic_error("TableStream: column " + t.columns()[i].name + " differs from the layout");
    }
  }
  const hsize_t n = t.rows();
  if (impl_->csv) {
    try {
      CheckCsvText(t);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(impl_->csv->path() + ": " + e.what());
    }
    WriteBody(impl_->csv->stream(), t);
  }
  if (impl_->file.get() >= 0 && n > 0) {
    try {
      for (std::size_t i = 0; i < t.columns().size(); ++i) {
        const ColumnTable::Column& c = t.columns()[i];
        if (c.is_text) {
          impl_->text_rows[i].insert(impl_->text_rows[i].end(), c.text.begin(), c.text.end());
        } else {
          impl_->number_rows[i].insert(impl_->number_rows[i].end(), c.numbers.begin(), c.numbers.end());
        }
      }
      impl_->buffered += n;
      while (impl_->buffered >= kStreamChunkRows) impl_->WriteBuffered(kStreamChunkRows);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(impl_->h5->path() + ": " + e.what());
    }
  }
  rows_ += n;
}

void TableStream::SetText(const std::string& name, const std::string& value) {
  if (impl_->group.get() < 0) return;
  const h5::Id type = StringType();
  const char* p = value.c_str();
  impl_->Attribute(name, type.get(), type.get(), &p);
}

void TableStream::SetCount(const std::string& name, std::uint64_t value) {
  if (impl_->group.get() >= 0) impl_->Attribute(name, H5T_STD_U64LE, H5T_NATIVE_UINT64, &value);
}

void TableStream::SetFlag(const std::string& name, bool value) {
  const unsigned char v = value ? 1 : 0;
  if (impl_->group.get() >= 0) impl_->Attribute(name, H5T_STD_U8LE, H5T_NATIVE_UCHAR, &v);
}

void TableStream::SetTexts(const std::string& name, const std::vector<std::string>& values) {
  if (impl_->group.get() < 0) return;
  const h5::Id type = StringType();
  const std::vector<const char*> p = Pointers(values);
  const char* none = nullptr;
  h5::write::Attribute(impl_->group.get(), name, type.get(), type.get(), p.size(), p.empty() ? &none : p.data());
}

void TableStream::Commit() {
  if (impl_->csv) impl_->csv->Commit();
  if (impl_->h5) {
    try {
      impl_->WriteBuffered(impl_->buffered);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(impl_->h5->path() + ": " + e.what());
    }
    impl_->datasets.clear();
    impl_->group = h5::Id();
    if (impl_->file.get() >= 0 && H5Fflush(impl_->file.get(), H5F_SCOPE_GLOBAL) < 0) {
      throw std::runtime_error(impl_->h5->path() + ": HDF5: cannot flush the file");
    }
    impl_->file = h5::Id();
    impl_->h5->Commit();
  }
}

}  // namespace dtraj
