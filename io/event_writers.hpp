// The events table of a run: one row per facility-surface contact (rebound,
// target pass or hit, impact, coming to rest) of every finished sample,
// written as CSV and as HDF5 beside the summary (io/ensemble_writers.hpp).
// Both files are written atomically (io/atomic_file.hpp), numbers with
// the shortest text that reads back to the same double.
#pragma once

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "io/column_table.hpp"
#include "kernel/ensemble.hpp"

namespace dtraj {

struct EventTable {
  std::string case_name;
  std::vector<std::string> surface_names;  // index = ContactEvent::surface
  std::vector<std::string> sample_ids;     // index = sample - first_sample (CaseSampleSource::SampleId)
  std::int64_t first_sample = 0;           // the sample of sample_ids[0]
  std::vector<SampleContact> contacts;     // the rows, in order (EnsembleResult::contacts: by sample, then time)
};

// Events columns, in order: sample, id, t_s, surface (name), kind
// (ContactKindName), contact point x_m y_m z_m, surface normal nx ny nz
// (on the body's side), velocity before vx_in_mps vy_in_mps vz_in_mps and
// after vx_out_mps vy_out_mps vz_out_mps (all in W), normal_speed_mps,
// incidence_deg (0: head-on), kinetic_energy_J (translational, before),
// tangential_speed_mps, the contact point in the surface's own frame
// x_S_m y_S_m z_S_m (= x_m y_m z_m on a fixed surface) and its azimuth_S_deg
// about that frame's z axis, in [0, 360). Speeds, incidence and energy are
// relative to the surface (a moving one's velocity at the point subtracted).
// id, surface and kind are text, the others numbers.
const std::vector<std::string>& EventColumns();

// The writers check the table first: every contact's sample must have an id
// and its surface a name (std::runtime_error otherwise, naming the contact),
// and for CSV no id or name may hold a comma, a double quote or a line break.
void WriteEventsCsv(std::ostream& os, const EventTable& t);
// The events as the table both writers write (EventColumns(), a row per
// contact), checked like the HDF5 writer's.
ColumnTable EventColumnTable(const EventTable& t);
void WriteEventsCsvFile(const std::string& path, const EventTable& t);

// HDF5 file: group /events holding one 1-D dataset per column (64-bit
// floats; text as variable-length UTF-8 strings), each of contacts.size()
// elements, created in column order (tracked), and the group's attributes:
//   case (string), dtraj_version (string), columns (strings: the column
//   order), surfaces (strings: surface_names).
// Throws std::runtime_error naming the path on failure (no file is left).
void WriteEventsHdf5(const std::string& path, const EventTable& t);

// The events written while a run streams: the contacts of each batch
// appended to events.csv and events.h5 (either path may be empty), in the
// layout above; Finish() writes the attributes and renames both into place
// (destroyed unfinished, neither is left).
class EventsStream {
 public:
  EventsStream(const std::string& csv_path, const std::string& h5_path, const std::string& case_name,
               std::vector<std::string> surface_names);
  ~EventsStream();
  // `t` holds a batch's contacts and the ids of its samples (its surface names are the stream's)
  void Append(const EventTable& t);
  void Finish();
  std::uint64_t rows() const;

 private:
  std::string case_name_;
  std::vector<std::string> surface_names_;
  std::unique_ptr<TableStream> table_;
  std::string csv_, h5_;
};

}  // namespace dtraj
