#include "io/column_table.hpp"

#include <hdf5.h>

#include <atomic>
#include <ostream>
#include <stdexcept>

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

void WriteRows(std::ostream& os, const ColumnTable& t) {
  std::string line;
  for (const ColumnTable::Column& c : t.columns()) {
    if (!line.empty()) line.push_back(',');
    line += c.name;
  }
  line.push_back('\n');
  os << line;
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
  impl_->file = h5::Id(Checked(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), "create the file"),
                       H5Fclose);
}

Hdf5Builder::~Hdf5Builder() = default;

void Hdf5Builder::AddGroup(const std::string& path) {
  const h5::Id gcpl(Checked(H5Pcreate(H5P_GROUP_CREATE), "create a property list"), H5Pclose);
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

}  // namespace dtraj
