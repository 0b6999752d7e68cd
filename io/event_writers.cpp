#include "io/event_writers.hpp"

#include <cmath>
#include <cstdint>
#include <ostream>
#include <stdexcept>

#include "io/column_table.hpp"

namespace dtraj {

namespace {

// One events column: a text (id, surface, kind) or a number per contact.
struct Column {
  const char* name;
  std::string (*text)(const EventTable&, const SampleContact&);  // set for text columns
  double (*number)(const SampleContact&);                         // set for number columns
};

// The bearing of a point about the z axis of its frame, in [0, 360) deg: a
// vehicle's roll angle of a contact when the frame's z axis is its axis.
double AzimuthDeg(const Vec3d& p) {
  const double a = std::atan2(p.y, p.x) * kRadToDeg;
  return a < 0 ? a + 360.0 : a;
}

const std::vector<Column>& Columns() {
  using T = const EventTable&;
  using C = const SampleContact&;
  static const std::vector<Column> cols = {
      {"sample", nullptr, [](C c) { return static_cast<double>(c.sample); }},
      {"id", [](T t, C c) { return t.sample_ids[static_cast<std::size_t>(c.sample - t.first_sample)]; }, nullptr},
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
      {"tangential_speed_mps", nullptr, [](C c) { return c.event.tangential_speed_mps; }},
      {"x_S_m", nullptr, [](C c) { return c.event.p_S.x; }},
      {"y_S_m", nullptr, [](C c) { return c.event.p_S.y; }},
      {"z_S_m", nullptr, [](C c) { return c.event.p_S.z; }},
      {"azimuth_S_deg", nullptr, [](C c) { return AzimuthDeg(c.event.p_S); }},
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
    if (c.sample < t.first_sample || static_cast<std::uint64_t>(c.sample - t.first_sample) >= t.sample_ids.size()) {
      fail(i, "sample " + std::to_string(c.sample) + " has no id (" + std::to_string(t.sample_ids.size()) +
                  " sample ids)");
    }
    if (c.event.surface < 0 || static_cast<std::size_t>(c.event.surface) >= t.surface_names.size()) {
      fail(i, "surface " + std::to_string(c.event.surface) + " has no name (" +
                  std::to_string(t.surface_names.size()) + " surfaces)");
    }
    check_text(i, "id", t.sample_ids[static_cast<std::size_t>(c.sample - t.first_sample)]);
    check_text(i, "surface", t.surface_names[static_cast<std::size_t>(c.event.surface)]);
  }
}

// The events as a table of columns, in the order of Columns(), unchecked.
ColumnTable ToColumns(const EventTable& t) {
  ColumnTable out;
  for (const Column& c : Columns()) {
    if (c.text) {
      std::vector<std::string> v;
      v.reserve(t.contacts.size());
      for (const SampleContact& r : t.contacts) v.push_back(c.text(t, r));
      out.AddText(c.name, std::move(v));
    } else {
      std::vector<double> v;
      v.reserve(t.contacts.size());
      for (const SampleContact& r : t.contacts) v.push_back(c.number(r));
      out.AddNumbers(c.name, std::move(v));
    }
  }
  return out;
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

ColumnTable EventColumnTable(const EventTable& t) {
  CheckTable(t, false, "");
  return ToColumns(t);
}

void WriteEventsCsv(std::ostream& os, const EventTable& t) {
  CheckTable(t, true, "");
  WriteCsv(os, ToColumns(t));
}

void WriteEventsCsvFile(const std::string& path, const EventTable& t) {
  CheckTable(t, true, path + ": ");
  WriteCsvFile(path, ToColumns(t));
}

void WriteEventsHdf5(const std::string& path, const EventTable& t) {
  EventsStream stream("", path, t.case_name, t.surface_names);
  stream.Append(t);
  stream.Finish();
}

EventsStream::EventsStream(const std::string& csv_path, const std::string& h5_path, const std::string& case_name,
                           std::vector<std::string> surface_names)
    : case_name_(case_name), surface_names_(std::move(surface_names)), csv_(csv_path), h5_(h5_path) {
  EventTable empty;
  table_ = std::make_unique<TableStream>(csv_path, h5_path, "/events", ToColumns(empty));
}

EventsStream::~EventsStream() = default;

std::uint64_t EventsStream::rows() const { return table_->rows(); }

void EventsStream::Append(const EventTable& batch) {
  EventTable t = batch;
  t.surface_names = surface_names_;
  CheckTable(t, !csv_.empty(), (csv_.empty() ? h5_ : csv_) + ": ");
  table_->Append(ToColumns(t));
}

void EventsStream::Finish() {
  try {
    table_->SetText("case", case_name_);
    table_->SetText("dtraj_version", DTRAJ_VERSION);
    table_->SetTexts("surfaces", surface_names_);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(h5_ + ": " + e.what());
  }
  table_->Commit();
}

}  // namespace dtraj
