#include "coupling/io/hdf5_io.hpp"

#include <unistd.h>

#include <atomic>
#include <stdexcept>

#include "coupling/io/atomic_file.hpp"

namespace gouge::io {

namespace {
void close_id(hid_t id) {
  if (id < 0) return;
  switch (H5Iget_type(id)) {
    case H5I_FILE:
      H5Fclose(id);
      break;
    case H5I_GROUP:
      H5Gclose(id);
      break;
    case H5I_DATASET:
      H5Dclose(id);
      break;
    case H5I_DATASPACE:
      H5Sclose(id);
      break;
    case H5I_DATATYPE:
      H5Tclose(id);
      break;
    case H5I_ATTR:
      H5Aclose(id);
      break;
    case H5I_GENPROP_LST:
      H5Pclose(id);
      break;
    default:
      break;
  }
}

H5Handle file_access_without_locking() {
  quiet_hdf5_errors();
  H5Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate"));
  check(H5Pset_file_locking(fapl, false, true), "H5Pset_file_locking");
  return fapl;
}
}  // namespace

// HDF5 prints its error stack to stderr by default: a page for one missing attribute. gouge
// turns each failure into one message naming the call and object instead.
void quiet_hdf5_errors() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

H5Handle& H5Handle::operator=(H5Handle&& o) noexcept {
  if (this != &o) {
    close_id(id_);
    id_ = o.id_;
    o.id_ = H5I_INVALID_HID;
  }
  return *this;
}
H5Handle::~H5Handle() { close_id(id_); }

hid_t check(hid_t value, const std::string& call) {
  if (value < 0) throw std::runtime_error("HDF5 call " + call + " failed");
  return value;
}

H5Handle create_file(const std::string& path) {
  const H5Handle fapl = file_access_without_locking();
  return H5Handle(check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), "H5Fcreate(" + path + ")"));
}

namespace {
/// File access in memory: grows by 1 MiB, never written back by HDF5 itself.
H5Handle memory_access() {
  quiet_hdf5_errors();
  H5Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate"));
  check(H5Pset_fapl_core(fapl, 1 << 20, false), "H5Pset_fapl_core");
  return fapl;
}
}  // namespace

H5Handle create_memory_file() {
  // The name only labels the file among the open ones: unique per process and call.
  static std::atomic<unsigned long> counter{0};
  const std::string name = "gouge-memory-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".h5";
  const H5Handle fapl = memory_access();
  return H5Handle(check(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), "H5Fcreate(in memory)"));
}

void save_memory_file(hid_t file, const std::string& path) {
  check(H5Fflush(file, H5F_SCOPE_GLOBAL), "H5Fflush(" + path + ")");
  const ssize_t size = H5Fget_file_image(file, nullptr, 0);
  if (size < 0) throw std::runtime_error(path + ": HDF5 gave no file image");
  std::string image(static_cast<std::size_t>(size), '\0');
  if (H5Fget_file_image(file, image.data(), image.size()) != size)
    throw std::runtime_error(path + ": HDF5 file image incomplete");
  write_file_atomically(path, image);
}

namespace {
/// Opens an existing HDF5 file with the given access (on disk, or read into memory).
H5Handle open_existing(const std::string& path, unsigned flags, const char* how, const H5Handle& fapl) {
  H5E_BEGIN_TRY {
    if (H5Fis_hdf5(path.c_str()) <= 0) throw std::invalid_argument(path + ": not an HDF5 file, or missing");
  }
  H5E_END_TRY;
  hid_t id;
  H5E_BEGIN_TRY { id = H5Fopen(path.c_str(), flags, fapl); }
  H5E_END_TRY;
  if (id < 0) throw std::invalid_argument(path + ": cannot be opened " + how);
  return H5Handle(id);
}
H5Handle open_existing(const std::string& path, unsigned flags, const char* how) {
  return open_existing(path, flags, how, file_access_without_locking());
}
}  // namespace

H5Handle open_file_in_memory(const std::string& path) {
  return open_existing(path, H5F_ACC_RDWR, "as HDF5", memory_access());
}

H5Handle open_file(const std::string& path) { return open_existing(path, H5F_ACC_RDONLY, "as HDF5"); }

H5Handle open_file_for_update(const std::string& path) {
  return open_existing(path, H5F_ACC_RDWR, "for writing as HDF5");
}

H5Handle create_group(hid_t parent, const std::string& name) {
  return H5Handle(
      check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "H5Gcreate(" + name + ")"));
}

H5Handle open_group(hid_t parent, const std::string& name) {
  return H5Handle(check(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), "H5Gopen(" + name + ")"));
}

bool has_object(hid_t parent, const std::string& path) {
  // Walk each component: H5Lexists needs existing intermediate groups.
  std::string partial;
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    const std::size_t next = path.find('/', pos + 1);
    partial = path.substr(0, next);
    if (!partial.empty() && partial != "/") {
      htri_t exists;
      H5E_BEGIN_TRY { exists = H5Lexists(parent, partial.c_str(), H5P_DEFAULT); }
      H5E_END_TRY;
      if (exists <= 0) return false;
    }
    pos = next;
  }
  return true;
}

namespace {
/// An attribute of that name is replaced, not refused (a result judged again).
void drop_attribute(hid_t object, const std::string& name) {
  if (H5Aexists(object, name.c_str()) > 0) check(H5Adelete(object, name.c_str()), "H5Adelete(" + name + ")");
}
}  // namespace

void write_attribute(hid_t object, const std::string& name, double value) {
  drop_attribute(object, name);
  H5Handle space(check(H5Screate(H5S_SCALAR), "H5Screate"));
  H5Handle attr(check(H5Acreate2(object, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT),
                      "H5Acreate(" + name + ")"));
  check(H5Awrite(attr, H5T_NATIVE_DOUBLE, &value), "H5Awrite(" + name + ")");
}

void write_attribute(hid_t object, const std::string& name, const std::string& value) {
  drop_attribute(object, name);
  H5Handle type(check(H5Tcopy(H5T_C_S1), "H5Tcopy"));
  check(H5Tset_size(type, value.empty() ? 1 : value.size()), "H5Tset_size");
  check(H5Tset_cset(type, H5T_CSET_UTF8), "H5Tset_cset");
  H5Handle space(check(H5Screate(H5S_SCALAR), "H5Screate"));
  H5Handle attr(
      check(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), "H5Acreate(" + name + ")"));
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  check(H5Awrite(attr, type, padded.data()), "H5Awrite(" + name + ")");
}

void write_dataset(hid_t parent, const std::string& name, const std::vector<double>& values) {
  const hsize_t dims[1] = {values.size()};
  H5Handle space(check(H5Screate_simple(1, dims, nullptr), "H5Screate_simple"));
  H5Handle set(check(H5Dcreate2(parent, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                     "H5Dcreate(" + name + ")"));
  if (!values.empty())
    check(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "H5Dwrite(" + name + ")");
}

void write_dataset(hid_t parent, const std::string& name, const std::vector<std::vector<double>>& rows) {
  const std::size_t cols = rows.empty() ? 0 : rows.front().size();
  std::vector<double> flat;
  flat.reserve(rows.size() * cols);
  for (const auto& r : rows) {
    if (r.size() != cols) throw std::runtime_error("write_dataset(" + name + "): ragged rows");
    flat.insert(flat.end(), r.begin(), r.end());
  }
  const hsize_t dims[2] = {rows.size(), cols};
  H5Handle space(check(H5Screate_simple(2, dims, nullptr), "H5Screate_simple"));
  H5Handle set(check(H5Dcreate2(parent, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                     "H5Dcreate(" + name + ")"));
  if (!flat.empty())
    check(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, flat.data()), "H5Dwrite(" + name + ")");
}

bool has_attribute(hid_t object, const std::string& name) { return H5Aexists(object, name.c_str()) > 0; }

double read_double_attribute(hid_t object, const std::string& name) {
  if (!has_attribute(object, name)) throw std::invalid_argument("attribute " + name + " is missing");
  H5Handle attr(check(H5Aopen(object, name.c_str(), H5P_DEFAULT), "H5Aopen(" + name + ")"));
  H5Handle type(check(H5Aget_type(attr), "H5Aget_type"));
  const H5T_class_t kind = H5Tget_class(type);
  if (kind != H5T_FLOAT && kind != H5T_INTEGER)
    throw std::invalid_argument("attribute " + name + " is not a number (expected a float or integer scalar)");
  double value = 0;
  check(H5Aread(attr, H5T_NATIVE_DOUBLE, &value), "H5Aread(" + name + ")");
  return value;
}

std::string read_string_attribute(hid_t object, const std::string& name) {
  if (!has_attribute(object, name)) throw std::invalid_argument("attribute " + name + " is missing");
  H5Handle attr(check(H5Aopen(object, name.c_str(), H5P_DEFAULT), "H5Aopen(" + name + ")"));
  H5Handle type(check(H5Aget_type(attr), "H5Aget_type"));
  if (H5Tget_class(type) != H5T_STRING)
    throw std::invalid_argument("attribute " + name + " is not a string (expected a fixed- or variable-length string)");
  if (H5Tis_variable_str(type) > 0) {
    // Variable length (h5py's default for str): the memory type must carry the file's
    // character set (UTF-8 from h5py), or HDF5 refuses the conversion.
    H5Handle mem(check(H5Tcopy(H5T_C_S1), "H5Tcopy"));
    H5Tset_size(mem, H5T_VARIABLE);
    H5Tset_cset(mem, H5Tget_cset(type));
    char* raw = nullptr;
    check(H5Aread(attr, mem, &raw), "H5Aread(" + name + ")");
    std::string out = raw ? raw : "";
    H5free_memory(raw);
    return out;
  }
  const std::size_t size = H5Tget_size(type);
  std::string out(size, '\0');
  check(H5Aread(attr, type, out.data()), "H5Aread(" + name + ")");
  while (!out.empty() && out.back() == '\0') out.pop_back();
  return out;
}

namespace {

/// A dataset gouge reads must hold numbers (integer or floating point of at most 8 bytes) and at
/// most 1e8 of them: a damaged or foreign file claiming a type of gigabytes per element or
/// billions of elements is refused by name before any memory is set aside for it.
void check_numeric(hid_t set, hid_t space, const std::string& name) {
  H5Handle type(check(H5Dget_type(set), "H5Dget_type(" + name + ")"));
  const H5T_class_t kind = H5Tget_class(type);
  const std::size_t bytes = H5Tget_size(type);
  if ((kind != H5T_FLOAT && kind != H5T_INTEGER) || bytes == 0 || bytes > 8)
    throw std::invalid_argument("dataset " + name + ": not stored as numbers of at most 8 bytes (class " +
                                std::to_string(static_cast<int>(kind)) + ", " + std::to_string(bytes) + " bytes)");
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n < 0 || n > 100000000)
    throw std::invalid_argument("dataset " + name + ": claims " + std::to_string(n) +
                                " values (gouge reads at most 1e8 per dataset)");
}

}  // namespace

std::vector<double> read_dataset(hid_t parent, const std::string& name) {
  if (!has_object(parent, name)) throw std::invalid_argument("dataset " + name + " is missing");
  H5Handle set(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "H5Dopen(" + name + ")"));
  H5Handle space(check(H5Dget_space(set), "H5Dget_space"));
  check_numeric(set, space, name);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<double> values(static_cast<std::size_t>(n));
  if (n > 0)
    check(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "H5Dread(" + name + ")");
  return values;
}

std::vector<std::vector<double>> read_dataset_2d(hid_t parent, const std::string& name) {
  if (!has_object(parent, name)) throw std::invalid_argument("dataset " + name + " is missing");
  H5Handle set(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "H5Dopen(" + name + ")"));
  H5Handle space(check(H5Dget_space(set), "H5Dget_space"));
  hsize_t dims[2] = {0, 0};
  if (H5Sget_simple_extent_ndims(space) != 2) throw std::invalid_argument("dataset " + name + " is not 2D");
  check_numeric(set, space, name);
  H5Sget_simple_extent_dims(space, dims, nullptr);
  std::vector<double> flat(dims[0] * dims[1]);
  if (!flat.empty())
    check(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, flat.data()), "H5Dread(" + name + ")");
  std::vector<std::vector<double>> rows(dims[0]);
  for (hsize_t r = 0; r < dims[0]; ++r) rows[r].assign(flat.begin() + r * dims[1], flat.begin() + (r + 1) * dims[1]);
  return rows;
}

}  // namespace gouge::io
