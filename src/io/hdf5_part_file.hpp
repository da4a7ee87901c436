#pragma once
// The create and close of an HDF5 file written as "<path>.part" (internal to src/io: io::FieldFile and the
// checkpoint writer), so that a full disk is reported as write_failure() and never crashes the library.
#include <hdf5.h>

#include <cerrno>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "hemo/io/output_files.hpp"

namespace hemo::io::detail {

// Creates `tmp` (truncating); on failure removes it and throws: write_failure() when the device is full, else
// "<path>: cannot create <what>".
inline hid_t create_part_file(const std::string& path, const std::string& tmp, const std::string& what) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions, not library printouts
  errno = 0;
  const hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file >= 0) return file;
  const int error = errno;
  std::remove(tmp.c_str());
  throw std::runtime_error(error == ENOSPC || error == EDQUOT ? write_failure(path, error)
                                                              : path + ": cannot create " + what);
}

// Closes `file` and forgets it (-1) before any error is thrown: HDF5 writes most of a file when it closes it,
// and a failed close has released the handle already, so a second H5Fclose (a destructor's) would crash in the
// library.
inline void close_part_file(hid_t& file, const std::string& path) {
  errno = 0;
  const herr_t closed = H5Fclose(file);
  const int error = errno;
  file = -1;
  if (closed < 0) throw std::runtime_error(write_failure(path, error));
}

}  // namespace hemo::io::detail
