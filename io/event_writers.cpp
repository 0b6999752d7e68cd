#include "io/event_writers.hpp"

#include <hdf5.h>

#include <cstdint>
#include <ostream>
#include <stdexcept>

#include "io/hdf5_util.hpp"
#include "io/output_writers.hpp"

namespace dtraj {

namespace {

// One events column: a text (id, surface, kind) or a number per contact.
struct Column {
  const char* name;
  std::string (*text)(const EventTable&, const SampleContact&);  // set for text columns
  double (*number)(const SampleContact&);                         // set for number columns
};

const std::vector<Column>& Columns() {
  using T = const EventTable&;
  using C = const SampleContact&;
  static const std::vector<Column> cols = {
      {"sample", nullptr, [](C c) { return static_cast<double>(c.sample); }},
      {"id", [](T t, C c) { return t.sample_ids[static_cast<std::size_t>(c.sample)]; }, nullptr},
      {"t_s", nullptr, [](C c) { return c.event.t_s; }},
      {"surface", [](T t, C c) { return t.surface_names[static_cast<std::size_t>(c.event.surface)]; }, nullptr},
      {"kind", [](T, C c) { return std::string(ContactKindName(c.event.kind)); }, nullptr},
      {"x_m", nullptr, [](C c) { return c.event.p_W.x; }},
      {"y_m", nullptr, [](C c) { return c.event.p_W.y; }},
      {"z_m", nullptr, [](C c) { return c.event.p_W.z; }},
      {"nx", nullptr, [](C c) { return c.event.n_W.x; }},
      {"ny", nullptr, [](C c) { return c.event.n_W.y; }},
      {"nz", nullptr, [](C c) { return c.event.n_W.z; }},
      {"vx_in_mps", nullptr, [](C c) { return c.event.v_in_W.x; }},
      {"vy_in_mps", nullptr, [](C c) { return c.event.v_in_W.y; }},
      {"vz_in_mps", nullptr, [](C c) { return c.event.v_in_W.z; }},
      {"vx_out_mps", nullptr, [](C c) { return c.event.v_out_W.x; }},
      {"vy_out_mps", nullptr, [](C c) { return c.event.v_out_W.y; }},
      {"vz_out_mps", nullptr, [](C c) { return c.event.v_out_W.z; }},
      {"normal_speed_mps", nullptr, [](C c) { return c.event.normal_speed_mps; }},
      {"incidence_deg", nullptr, [](C c) { return c.event.incidence_deg; }},
      {"kinetic_energy_J", nullptr, [](C c) { return c.event.kinetic_energy_J; }},
  };
  return cols;
}

// Every contact's sample has an id and its surface a name; for CSV, neither
// holds a character that would break the row. `where` prefixes the message.
void CheckTable(const EventTable& t, bool csv, const std::string& where) {
  auto fail = [&](std::size_t i, const std::string& why) {
    throw std::runtime_error(where + "events: contact " + std::to_string(i) + ": " + why);
  };
  auto check_text = [&](std::size_t i, const char* what, const std::string& s) {
    if (csv && s.find_first_of(",\"\r\n") != std::string::npos) {
      fail(i, std::string(what) + " '" + s + "' holds a comma, a double quote or a line break (not allowed in CSV)");
    }
  };
  for (std::size_t i = 0; i < t.contacts.size(); ++i) {
    const SampleContact& c = t.contacts[i];
    if (c.sample < 0 || static_cast<std::uint64_t>(c.sample) >= t.sample_ids.size()) {
      fail(i, "sample " + std::to_string(c.sample) + " has no id (" + std::to_string(t.sample_ids.size()) +
                  " sample ids)");
    }
    if (c.event.surface < 0 || static_cast<std::size_t>(c.event.surface) >= t.surface_names.size()) {
      fail(i, "surface " + std::to_string(c.event.surface) + " has no name (" +
                  std::to_string(t.surface_names.size()) + " surfaces)");
    }
    check_text(i, "id", t.sample_ids[static_cast<std::size_t>(c.sample)]);
    check_text(i, "surface", t.surface_names[static_cast<std::size_t>(c.event.surface)]);
  }
}

void WriteRows(std::ostream& os, const EventTable& t) {
  const std::vector<Column>& cols = Columns();
  std::string line;
  for (const Column& c : cols) {
    if (!line.empty()) line.push_back(',');
    line += c.name;
  }
  line.push_back('\n');
  os << line;
  for (const SampleContact& r : t.contacts) {
    line.clear();
    for (std::size_t i = 0; i < cols.size(); ++i) {
      if (i > 0) line.push_back(',');
      line += cols[i].text ? cols[i].text(t, r) : FormatNumber(cols[i].number(r));
    }
    line.push_back('\n');
    os << line;
  }
}

// --- HDF5 --------------------------------------------------------------------

hid_t Checked(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: cannot " + what + ": " + h5::ErrorStackText());
  return id;
}

void CheckedRc(herr_t rc, const std::string& what) { Checked(static_cast<hid_t>(rc), what); }

// variable-length UTF-8 string type
h5::Id StringType() {
  h5::Id t(Checked(H5Tcopy(H5T_C_S1), "copy the string type"), H5Tclose);
  CheckedRc(H5Tset_size(t.get(), H5T_VARIABLE), "make a variable-length string type");
  CheckedRc(H5Tset_cset(t.get(), H5T_CSET_UTF8), "make a UTF-8 string type");
  return t;
}

// A 1-D string dataset (`attribute`: a 1-D attribute) of obj.
void Strings(hid_t obj, const std::string& name, const std::vector<std::string>& v, bool attribute) {
  const h5::Id type = StringType();
  std::vector<const char*> p;
  p.reserve(v.size());
  for (const std::string& s : v) p.push_back(s.c_str());
  if (attribute) {
    const char* none = nullptr;  // H5Awrite wants a buffer even for no elements
    h5::write::Attribute(obj, name, type.get(), type.get(), p.size(), p.empty() ? &none : p.data());
  } else {
    h5::write::Dataset(obj, name, type.get(), type.get(), p.size(), p.data());
  }
}

// A scalar string attribute of obj.
void StringAttribute(hid_t obj, const char* name, const std::string& value) {
  const h5::Id type = StringType();
  const h5::Id space(Checked(H5Screate(H5S_SCALAR), "create a dataspace"), H5Sclose);
  const h5::Id a(Checked(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                         std::string("create attribute ") + name),
                 H5Aclose);
  const char* p = value.c_str();
  CheckedRc(H5Awrite(a.get(), type.get(), &p), "write a string attribute");
}

// The whole events file, built in memory (HDF5's core driver, no backing
// file), so that it reaches the disk through WriteFileAtomically.
std::vector<char> Hdf5Image(const EventTable& t) {
  const h5::Quiet quiet;
  const h5::Id fapl(Checked(H5Pcreate(H5P_FILE_ACCESS), "create a property list"), H5Pclose);
  CheckedRc(H5Pset_fapl_core(fapl.get(), 1 << 20, 0), "select the in-memory driver");
  const h5::Id f(Checked(H5Fcreate("events.h5", H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), "create the file"),
                 H5Fclose);
  {
    const h5::Id gcpl(Checked(H5Pcreate(H5P_GROUP_CREATE), "create a property list"), H5Pclose);
    CheckedRc(H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
            "track the creation order");
    const h5::Id g(Checked(H5Gcreate2(f.get(), "events", H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), "create /events"),
                   H5Gclose);
    for (const Column& c : Columns()) {
      if (c.text) {
        std::vector<std::string> v;
        v.reserve(t.contacts.size());
        for (const SampleContact& r : t.contacts) v.push_back(c.text(t, r));
        Strings(g.get(), c.name, v, false);
      } else {
        std::vector<double> v;
        v.reserve(t.contacts.size());
        for (const SampleContact& r : t.contacts) v.push_back(c.number(r));
        h5::write::Dataset(g.get(), c.name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.size(), v.data());
      }
    }
    StringAttribute(g.get(), "case", t.case_name);
    StringAttribute(g.get(), "dtraj_version", DTRAJ_VERSION);
    Strings(g.get(), "columns", EventColumns(), true);
    Strings(g.get(), "surfaces", t.surface_names, true);
  }
  CheckedRc(H5Fflush(f.get(), H5F_SCOPE_GLOBAL), "flush the file");
  const ssize_t n = H5Fget_file_image(f.get(), nullptr, 0);
  if (n < 0) Checked(static_cast<hid_t>(n), "take the file image");
  std::vector<char> image(static_cast<std::size_t>(n));
  Checked(static_cast<hid_t>(H5Fget_file_image(f.get(), image.data(), image.size())), "take the file image");
  return image;
}

}  // namespace

const std::vector<std::string>& EventColumns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const Column& c : Columns()) v.emplace_back(c.name);
    return v;
  }();
  return names;
}

void WriteEventsCsv(std::ostream& os, const EventTable& t) {
  CheckTable(t, true, "");
  WriteRows(os, t);
}

void WriteEventsCsvFile(const std::string& path, const EventTable& t) {
  CheckTable(t, true, path + ": ");
  WriteFileAtomically(path, [&](std::ostream& os) { WriteRows(os, t); });
}

void WriteEventsHdf5(const std::string& path, const EventTable& t) {
  CheckTable(t, false, path + ": ");
  std::vector<char> image;
  try {
    image = Hdf5Image(t);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  WriteFileAtomically(path, [&](std::ostream& os) { os.write(image.data(), static_cast<std::streamsize>(image.size())); });
}

}  // namespace dtraj
