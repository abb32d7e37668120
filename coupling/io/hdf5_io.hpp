#pragma once
// Thin RAII layer over the HDF5 C API: owned ids, checked calls, and the few shapes gouge
// writes and reads (scalar attributes, 1D and 2D double datasets).
#include <hdf5.h>

#include <string>
#include <vector>

namespace gouge::io {

/// Owns one HDF5 id and closes it with the matching H5?close.
class H5Handle {
 public:
  H5Handle() = default;
  explicit H5Handle(hid_t id) : id_(id) {}
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  H5Handle(H5Handle&& o) noexcept : id_(o.id_) { o.id_ = H5I_INVALID_HID; }
  H5Handle& operator=(H5Handle&& o) noexcept;
  ~H5Handle();
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

/// Stops HDF5 from printing its error stack (each failure becomes one message instead).
void quiet_hdf5_errors();

/// Throws std::runtime_error naming the call when an HDF5 id or status is negative.
hid_t check(hid_t value, const std::string& call);

H5Handle create_file(const std::string& path);
/// A new HDF5 file held in memory (core driver, no backing store): nothing reaches the disk until
/// save_memory_file, so a full disk can never leave a torn or half-flushed HDF5 file.
H5Handle create_memory_file();
/// An existing file read into memory to be changed there (the file on disk is not touched).
H5Handle open_file_in_memory(const std::string& path);
/// Writes a memory file's image to `path` with write_file_atomically (atomic_file.hpp): the
/// previous file stays whole when the write fails, and the error names `path`.
void save_memory_file(hid_t file, const std::string& path);
/// Opens read-only without file locking; throws std::invalid_argument for a missing or
/// non-HDF5 file.
H5Handle open_file(const std::string& path);
/// Open an existing file read-write (to rewrite its /summary; callers work on a copy and rename).
H5Handle open_file_for_update(const std::string& path);
H5Handle create_group(hid_t parent, const std::string& name);
H5Handle open_group(hid_t parent, const std::string& name);
bool has_object(hid_t parent, const std::string& path);

/// Writes or replaces the attribute.
void write_attribute(hid_t object, const std::string& name, double value);
void write_attribute(hid_t object, const std::string& name, const std::string& value);
void write_dataset(hid_t parent, const std::string& name, const std::vector<double>& values);
void write_dataset(hid_t parent, const std::string& name, const std::vector<std::vector<double>>& rows);

bool has_attribute(hid_t object, const std::string& name);
double read_double_attribute(hid_t object, const std::string& name);
std::string read_string_attribute(hid_t object, const std::string& name);
std::vector<double> read_dataset(hid_t parent, const std::string& name);
/// 2D dataset as rows.
std::vector<std::vector<double>> read_dataset_2d(hid_t parent, const std::string& name);

}  // namespace gouge::io
