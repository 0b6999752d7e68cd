#include "io/hdf5_util.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace dtraj::h5 {
namespace {

herr_t CollectError(unsigned /*n*/, const H5E_error2_t* e, void* out) {
  auto* v = static_cast<std::vector<std::string>*>(out);
  if (e && e->desc && e->desc[0]) v->emplace_back(e->desc);
  return 0;
}

std::string HexBytes(const unsigned char* p, std::size_t n) {
  static const char* kHex = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    if (i) s += ' ';
    s += kHex[p[i] >> 4];
    s += kHex[p[i] & 15];
  }
  return s;
}

std::string JoinPath(const std::string& a, const std::string& b) {
  if (a.empty() || a == "/") return "/" + b;
  return a + "/" + b;
}

// Why the numbers of dataset `d` (file type `type`) cannot be real data, or ""
// when they can: a number type of an impossible width, or more elements than
// the file stores bytes for (or than a filter such as deflate could expand). A
// damaged file can declare either, and HDF5 allocates for them (gigabytes for
// a few kB of file) before it fails.
std::string ImplausibleNumbers(hid_t d, hid_t type, std::size_t n, hsize_t file_bytes) {
  const H5T_class_t cls = H5Tget_class(type);
  const std::size_t width = H5Tget_size(type);
  auto number_ok = [](H5T_class_t c, std::size_t w) {
    return c == H5T_FLOAT ? w == 4 || w == 8 : c == H5T_INTEGER && (w == 1 || w == 2 || w == 4 || w == 8);
  };
  if (cls == H5T_COMPOUND) {
    const int members = H5Tget_nmembers(type);
    if (members < 0 || members > 64) return "a compound type of " + std::to_string(members) + " members";
    for (int m = 0; m < members; ++m) {
      const Id mt(H5Tget_member_type(type, static_cast<unsigned>(m)), H5Tclose);
      const std::size_t w = H5Tget_size(mt.get());
      if (!number_ok(H5Tget_class(mt.get()), w)) return "a compound member " + std::to_string(w) + " bytes wide";
    }
  } else if (!number_ok(cls, width)) {
    return "numbers " + std::to_string(width) + " bytes wide";
  }
  if (n == 0) return "";
  const Id dcpl(H5Dget_create_plist(d), H5Pclose);
  const bool filtered = dcpl.valid() && H5Pget_nfilters(dcpl.get()) > 0;
  // what the layout message claims, which a damaged file can inflate; never more than the file
  const hsize_t stored = std::min(H5Dget_storage_size(d), file_bytes);
  // deflate, the usual filter, shrinks data by at most about 1032:1
  const hsize_t limit = filtered ? stored * 1032 + 65536 : stored;
  if (width == 0 || limit / width < n) {
    return std::to_string(n) + " elements of " + std::to_string(width) + " bytes declared, but only " +
           std::to_string(stored) + " bytes stored" + (filtered ? " (filtered)" : "");
  }
  return "";
}

// What the superblock at offset 0 says about an unfinished file: its
// end-of-file address against the real size, and the open-for-write flag.
std::string SuperblockDiagnosis(const std::string& path, std::uintmax_t size) {
  std::array<unsigned char, 96> b{};
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(b.size()));
  const auto got = static_cast<std::size_t>(in.gcount());
  if (got < 16) return "";
  const unsigned ver = b[8];
  std::size_t osz = 0, flags_at = 0, flags_len = 0, base_at = 0;
  if (ver == 0 || ver == 1) {
    osz = b[13];
    flags_at = 20;
    flags_len = 4;
    base_at = ver == 0 ? 24 : 28;
  } else if (ver == 2 || ver == 3) {
    osz = b[9];
    flags_at = 11;
    flags_len = 1;
    base_at = 12;
  } else {
    return "superblock version " + std::to_string(ver) + " is unknown";
  }
  if ((osz != 4 && osz != 8) || base_at + 3 * osz > got) return "";
  auto le = [&](std::size_t at, std::size_t n) {
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) v |= std::uint64_t{b[at + i]} << (8 * i);
    return v;
  };
  const std::uint64_t flags = le(flags_at, flags_len);
  const std::uint64_t base = le(base_at, osz), eof = le(base_at + 2 * osz, osz);
  std::string s;
  if (eof != ~std::uint64_t{0} >> (64 - 8 * osz) && base + eof != size) {
    s = "the superblock (version " + std::to_string(ver) + ") records an end-of-file address of " +
        std::to_string(base + eof) + " bytes but the file has " + std::to_string(size) +
        (base + eof < size ? " (the writer never finished updating it)" : " (the file is truncated)");
  }
  if (flags & 1u) s += std::string(s.empty() ? "the" : "; its") + " 'open for write' flag is set";
  return s;
}

}  // namespace

void QuietLibrary() {
  // every time, not once: a thread-safe HDF5 keeps this setting per thread
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

std::string ErrorStackText() {
  std::vector<std::string> descs;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, CollectError, &descs);
  // innermost first: the deepest message is usually the actual reason
  std::string s;
  int kept = 0;
  for (auto it = descs.rbegin(); it != descs.rend() && kept < 3; ++it) {
    if (s.find(*it) != std::string::npos) continue;
    if (!s.empty()) s += "; ";
    s += *it;
    ++kept;
  }
  return s;
}

// --- File ---------------------------------------------------------------------

File::File(std::string path) : path_(std::move(path)) {
  QuietLibrary();
  // check existence and the signature ourselves, for a plain message
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path_, ec)) Fail("cannot open: no such file");
  std::array<unsigned char, 8> head{};
  std::uintmax_t size = std::filesystem::file_size(path_, ec);
  {
    std::ifstream in(path_, std::ios::binary);
    if (!in) Fail("cannot open the file for reading");
    in.read(reinterpret_cast<char*>(head.data()), static_cast<std::streamsize>(head.size()));
  }
  static constexpr std::array<unsigned char, 8> kSig{0x89, 0x48, 0x44, 0x46, 0x0d, 0x0a, 0x1a, 0x0a};
  const htri_t is_h5 = H5Fis_hdf5(path_.c_str());
  if (is_h5 <= 0 && head != kSig) {
    Fail("not an HDF5 file: expected the signature 89 48 44 46 0d 0a 1a 0a, found " +
         HexBytes(head.data(), size < 8 ? static_cast<std::size_t>(size) : 8));
  }
  const hid_t f = H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) {
    const std::string reason = ErrorStackText();
    const std::string diagnosis = SuperblockDiagnosis(path_, size);
    unsigned maj = 0, min = 0, rel = 0;
    H5get_libversion(&maj, &min, &rel);
    Fail("HDF5 " + std::to_string(maj) + "." + std::to_string(min) + "." + std::to_string(rel) +
         " refuses to open this HDF5 file" + (diagnosis.empty() ? "" : ": " + diagnosis + ",") +
         " an incomplete or corrupt write (HDF5 says: " + (reason.empty() ? "no reason given" : reason) + ")");
  }
  file_ = Id(f, H5Fclose);
}

void File::Fail(const std::string& message) const { throw InputError(FileLoc{path_, 0}, message); }

bool File::Exists(const std::string& obj_path) const {
  std::string prefix;
  std::size_t pos = 0;
  while (pos <= obj_path.size()) {
    std::size_t next = obj_path.find('/', pos);
    if (next == std::string::npos) next = obj_path.size();
    const std::string part = obj_path.substr(pos, next - pos);
    if (!part.empty()) {
      prefix = JoinPath(prefix, part);
      const htri_t exists = H5Lexists(file_.get(), prefix.c_str(), H5P_DEFAULT);
      // an error is not absence: a damaged group (or a buffer sized from a
      // damaged header that cannot be allocated) must not read as "missing"
      if (exists < 0) Fail("cannot look up " + prefix + " (a damaged group?): " + ErrorStackText());
      if (exists == 0) return false;
    }
    pos = next + 1;
  }
  return true;
}

bool File::IsGroup(const std::string& obj_path) const {
  if (!Exists(obj_path)) return false;
  const Id g(H5Gopen2(file_.get(), obj_path.c_str(), H5P_DEFAULT), H5Gclose);
  return g.valid();
}

std::vector<std::string> File::Children(const std::string& group) const {
  const Id g(H5Gopen2(file_.get(), group.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) Fail("cannot open group " + group + ": " + ErrorStackText());
  H5G_info_t info{};
  if (H5Gget_info(g.get(), &info) < 0) Fail("cannot list group " + group + ": " + ErrorStackText());
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len = H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) Fail("cannot read the link names of group " + group);
    std::string name(static_cast<std::size_t>(len) + 1, '\0');
    H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(len));
    names.push_back(std::move(name));
  }
  return names;
}

bool File::HasAttribute(const std::string& obj, const std::string& attr) const {
  if (!Exists(obj)) return false;
  return H5Aexists_by_name(file_.get(), obj.c_str(), attr.c_str(), H5P_DEFAULT) > 0;
}

std::int64_t File::IntAttribute(const std::string& obj, const std::string& attr) const {
  const std::string what = "attribute " + obj + " @" + attr;
  if (!HasAttribute(obj, attr)) Fail("missing " + what + " (expected an integer)");
  const Id a(H5Aopen_by_name(file_.get(), obj.c_str(), attr.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid()) Fail("cannot open " + what + ": " + ErrorStackText());
  const Id type(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_INTEGER) Fail(what + " is not an integer");
  const Id space(H5Aget_space(a.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n != 1) Fail(what + " has " + std::to_string(n) + " elements, expected 1");
  std::int64_t v = 0;
  if (H5Aread(a.get(), H5T_NATIVE_INT64, &v) < 0) Fail("cannot read " + what + ": " + ErrorStackText());
  return v;
}

Id File::OpenDataset(const std::string& dataset) const {
  if (!Exists(dataset)) Fail("missing dataset " + dataset);
  Id d(H5Dopen2(file_.get(), dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) Fail("cannot open dataset " + dataset + ": " + ErrorStackText());
  return d;
}

std::size_t File::Length1D(hid_t space, const std::string& what) const {
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) Fail("cannot read the shape of " + what);
  if (rank > 1) Fail(what + " has rank " + std::to_string(rank) + ", expected a 1-D array");
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n < 0) Fail("cannot read the size of " + what);
  return static_cast<std::size_t>(n);
}

std::size_t File::Length(const std::string& dataset) const {
  const Id d = OpenDataset(dataset);
  const Id space(H5Dget_space(d.get()), H5Sclose);
  return Length1D(space.get(), "dataset " + dataset);
}

H5T_class_t File::TypeClass(const std::string& dataset) const {
  const Id d = OpenDataset(dataset);
  const Id type(H5Dget_type(d.get()), H5Tclose);
  return H5Tget_class(type.get());
}

void File::CheckNumbers(hid_t d, hid_t type, std::size_t n, const std::string& dataset) const {
  hsize_t file_bytes = 0;
  if (H5Fget_filesize(file_.get(), &file_bytes) < 0) Fail("cannot read the file's size: " + ErrorStackText());
  const std::string why = ImplausibleNumbers(d, type, n, file_bytes);
  if (!why.empty()) Fail("dataset " + dataset + " cannot be read: " + why + " (a damaged file)");
}

std::vector<std::int64_t> File::ReadInts(const std::string& dataset) const {
  const Id d = OpenDataset(dataset);
  const Id type(H5Dget_type(d.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_INTEGER) Fail("dataset " + dataset + " is not an integer array");
  const Id space(H5Dget_space(d.get()), H5Sclose);
  CheckNumbers(d.get(), type.get(), Length1D(space.get(), "dataset " + dataset), dataset);
  std::vector<std::int64_t> v(Length1D(space.get(), "dataset " + dataset));
  if (!v.empty() && H5Dread(d.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
    Fail("cannot read dataset " + dataset + ": " + ErrorStackText());
  }
  return v;
}

std::vector<std::uint8_t> File::ReadBytes(const std::string& dataset) const {
  const Id d = OpenDataset(dataset);
  const Id type(H5Dget_type(d.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_INTEGER || H5Tget_size(type.get()) != 1) {
    Fail("dataset " + dataset + " is not a byte (uint8) array");
  }
  const Id space(H5Dget_space(d.get()), H5Sclose);
  CheckNumbers(d.get(), type.get(), Length1D(space.get(), "dataset " + dataset), dataset);
  std::vector<std::uint8_t> v(Length1D(space.get(), "dataset " + dataset));
  if (!v.empty() && H5Dread(d.get(), H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
    Fail("cannot read dataset " + dataset + ": " + ErrorStackText());
  }
  return v;
}

std::vector<double> File::ReadReals(const std::string& dataset) const {
  const Id d = OpenDataset(dataset);
  const Id type(H5Dget_type(d.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) Fail("dataset " + dataset + " is not a real (float32/float64) array");
  const Id space(H5Dget_space(d.get()), H5Sclose);
  CheckNumbers(d.get(), type.get(), Length1D(space.get(), "dataset " + dataset), dataset);
  std::vector<double> v(Length1D(space.get(), "dataset " + dataset));
  if (!v.empty() && H5Dread(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
    Fail("cannot read dataset " + dataset + ": " + ErrorStackText());
  }
  return v;
}

std::vector<Vec3d> File::ReadXyz(const std::string& dataset) const {
  const Id d = OpenDataset(dataset);
  const Id type(H5Dget_type(d.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_COMPOUND) Fail("dataset " + dataset + " is not a compound {x,y,z}");
  for (const char* m : {"x", "y", "z"}) {
    const int idx = H5Tget_member_index(type.get(), m);
    if (idx < 0) Fail("dataset " + dataset + " has no compound member '" + m + "' (expected {x,y,z})");
    const Id mt(H5Tget_member_type(type.get(), static_cast<unsigned>(idx)), H5Tclose);
    const H5T_class_t c = H5Tget_class(mt.get());
    if (c != H5T_FLOAT && c != H5T_INTEGER) Fail("dataset " + dataset + " member '" + m + "' is not a real");
  }
  // memory type: the same member names, native doubles (HDF5 matches members by name)
  const Id mem(H5Tcreate(H5T_COMPOUND, sizeof(Vec3d)), H5Tclose);
  H5Tinsert(mem.get(), "x", offsetof(Vec3d, x), H5T_NATIVE_DOUBLE);
  H5Tinsert(mem.get(), "y", offsetof(Vec3d, y), H5T_NATIVE_DOUBLE);
  H5Tinsert(mem.get(), "z", offsetof(Vec3d, z), H5T_NATIVE_DOUBLE);
  const Id space(H5Dget_space(d.get()), H5Sclose);
  CheckNumbers(d.get(), type.get(), Length1D(space.get(), "dataset " + dataset), dataset);
  std::vector<Vec3d> v(Length1D(space.get(), "dataset " + dataset));
  if (!v.empty() && H5Dread(d.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
    Fail("cannot read dataset " + dataset + ": " + ErrorStackText());
  }
  return v;
}

// --- writers (fixtures) -----------------------------------------------------------

namespace write {
namespace {
hid_t Check(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: cannot " + what + ": " + ErrorStackText());
  return id;
}
void CheckRc(herr_t rc, const std::string& what) {
  if (rc < 0) throw std::runtime_error("HDF5: cannot " + what + ": " + ErrorStackText());
}
}  // namespace

Id UntimedCreation(hid_t cls) {
  QuietLibrary();
  Id p(Check(H5Pcreate(cls), "create a property list"), H5Pclose);
  CheckRc(H5Pset_obj_track_times(p.get(), false), "switch off the time stamps");
  return p;
}

Id CreateFile(const std::string& path) {
  const Id fcpl = UntimedCreation(H5P_FILE_CREATE);
  return Id(Check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT), "create " + path), H5Fclose);
}

Id CreateGroup(hid_t loc, const std::string& name) {
  const Id gcpl = UntimedCreation(H5P_GROUP_CREATE);
  return Id(Check(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), "create group " + name),
            H5Gclose);
}

void Dataset(hid_t loc, const std::string& name, hid_t file_type, hid_t mem_type, std::size_t n, const void* data) {
  QuietLibrary();
  const hsize_t dims[1] = {static_cast<hsize_t>(n)};
  const Id space(Check(H5Screate_simple(1, dims, nullptr), "create a dataspace"), H5Sclose);
  const Id dcpl = UntimedCreation(H5P_DATASET_CREATE);
  const Id set(Check(H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                     "create dataset " + name),
               H5Dclose);
  if (n > 0) CheckRc(H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + name);
}

void Attribute(hid_t obj, const std::string& name, hid_t file_type, hid_t mem_type, std::size_t n,
               const void* data) {
  QuietLibrary();
  const hsize_t dims[1] = {static_cast<hsize_t>(n)};
  const Id space(Check(H5Screate_simple(1, dims, nullptr), "create a dataspace"), H5Sclose);
  const Id a(Check(H5Acreate2(obj, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                   "create attribute " + name),
             H5Aclose);
  CheckRc(H5Awrite(a.get(), mem_type, data), "write attribute " + name);
}

void XyzDataset(hid_t loc, const std::string& name, hid_t real_type, const std::vector<Vec3d>& v) {
  QuietLibrary();
  const std::size_t w = H5Tget_size(real_type);
  const Id file_type(Check(H5Tcreate(H5T_COMPOUND, 3 * w), "create a compound type"), H5Tclose);
  CheckRc(H5Tinsert(file_type.get(), "x", 0, real_type), "insert x");
  CheckRc(H5Tinsert(file_type.get(), "y", w, real_type), "insert y");
  CheckRc(H5Tinsert(file_type.get(), "z", 2 * w, real_type), "insert z");
  const Id mem(Check(H5Tcreate(H5T_COMPOUND, sizeof(Vec3d)), "create a compound type"), H5Tclose);
  CheckRc(H5Tinsert(mem.get(), "x", offsetof(Vec3d, x), H5T_NATIVE_DOUBLE), "insert x");
  CheckRc(H5Tinsert(mem.get(), "y", offsetof(Vec3d, y), H5T_NATIVE_DOUBLE), "insert y");
  CheckRc(H5Tinsert(mem.get(), "z", offsetof(Vec3d, z), H5T_NATIVE_DOUBLE), "insert z");
  Dataset(loc, name, file_type.get(), mem.get(), v.size(), v.data());
}

}  // namespace write

}  // namespace dtraj::h5
