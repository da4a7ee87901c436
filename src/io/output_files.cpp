#include "hemo/io/output_files.hpp"

#include "hdf5_part_file.hpp"

#include <hdf5.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace hemo::io {

namespace {
// HDF5 closes its open files at exit from a handler it installs on its first call. A file whose close failed (a
// full disk) stays in its table half-released, and that handler then crashes (rc 139) after the run has reported
// the failure. Every file here is closed explicitly, so the handler is not needed: it is switched off before the
// first HDF5 call (a static initialiser runs before main).
const bool hdf5_exit_handler_off = H5dont_atexit() >= 0;
}  // namespace

std::string write_failure(const std::string& path, int error) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  const fs::space_info space = fs::space(dir, ec);
  const bool full = error == ENOSPC || error == EDQUOT || (!ec && space.available < 64 * 1024);
  if (full)
    return path + ": write failed: no space left on the device" +
           (ec ? std::string() : " (" + std::to_string(space.available / 1024) + " kB free at the time)");
  return path + ": write failed" + (error != 0 ? ": " + std::string(std::strerror(error)) : std::string());
}

void write_text_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".part";
  errno = 0;
  bool written = false;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write (" + std::strerror(errno) + ")");
    out << text;
    out.flush();
    written = bool(out);
    out.close();
    written = written && bool(out);
  }
  if (!written) {
    const int error = errno;
    std::remove(tmp.c_str());
    throw std::runtime_error(write_failure(path, error));
  }
  std::filesystem::rename(tmp, path);
}

void write_json_atomic(const std::string& path, const nlohmann::json& j) { write_text_atomic(path, j.dump(2) + "\n"); }

struct FieldFile::Impl {
  std::string path, tmp;
  hid_t file = -1;
  bool committed = false;

  // Creates every missing group on the way to an object path.
  void make_parents(const std::string& object) {
    std::size_t pos = 1;
    while ((pos = object.find('/', pos)) != std::string::npos) {
      const std::string group = object.substr(0, pos);
      if (H5Lexists(file, group.c_str(), H5P_DEFAULT) <= 0) {
        hid_t g = H5Gcreate2(file, group.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        if (g < 0) throw std::runtime_error(path + ": cannot create group " + group);
        H5Gclose(g);
      }
      ++pos;
    }
  }
  void write(const std::string& dataset, const std::vector<std::size_t>& dims, hid_t mem_type, hid_t file_type,
             const void* data) {
    make_parents(dataset);
    std::vector<hsize_t> d(dims.begin(), dims.end());
    hid_t space = H5Screate_simple(int(d.size()), d.data(), nullptr);
    if (H5Lexists(file, dataset.c_str(), H5P_DEFAULT) > 0) H5Ldelete(file, dataset.c_str(), H5P_DEFAULT);
    hid_t set = H5Dcreate2(file, dataset.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (set < 0) {
      H5Sclose(space);
      throw std::runtime_error(path + ": cannot create dataset " + dataset);
    }
    errno = 0;
    const herr_t st = H5Dwrite(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    const int error = errno;
    H5Dclose(set);
    H5Sclose(space);
    if (st < 0) throw std::runtime_error(write_failure(path, error) + " (dataset " + dataset + ")");
  }
};

FieldFile::FieldFile(std::string path) : impl_(std::make_unique<Impl>()) {
  impl_->path = std::move(path);
  impl_->tmp = impl_->path + ".part";
  impl_->file = detail::create_part_file(impl_->path, impl_->tmp, "the HDF5 file");
}

FieldFile::~FieldFile() {
  if (impl_->file >= 0) H5Fclose(impl_->file);
  if (!impl_->committed) std::remove(impl_->tmp.c_str());
}

void FieldFile::write(const std::string& dataset, const std::vector<std::size_t>& dims, const double* data) {
  impl_->write(dataset, dims, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, data);
}
void FieldFile::write(const std::string& dataset, const std::vector<std::size_t>& dims, const std::uint8_t* data) {
  impl_->write(dataset, dims, H5T_NATIVE_UINT8, H5T_STD_U8LE, data);
}

bool FieldFile::exists(const std::string& object) const {
  return object == "/" || H5Lexists(impl_->file, object.c_str(), H5P_DEFAULT) > 0;
}

void FieldFile::attribute(const std::string& object, const std::string& name, double value) {
  if (!exists(object)) impl_->make_parents(object + "/");
  hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists_by_name(impl_->file, object.c_str(), name.c_str(), H5P_DEFAULT) > 0)
    H5Adelete_by_name(impl_->file, object.c_str(), name.c_str(), H5P_DEFAULT);
  hid_t a = H5Acreate_by_name(impl_->file, object.c_str(), name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT,
                              H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) {
    H5Sclose(space);
    throw std::runtime_error(impl_->path + ": cannot create attribute " + name + " on " + object);
  }
  H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
  H5Aclose(a);
  H5Sclose(space);
}

void FieldFile::attribute(const std::string& object, const std::string& name, const std::string& value) {
  if (!exists(object)) impl_->make_parents(object + "/");
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists_by_name(impl_->file, object.c_str(), name.c_str(), H5P_DEFAULT) > 0)
    H5Adelete_by_name(impl_->file, object.c_str(), name.c_str(), H5P_DEFAULT);
  hid_t a = H5Acreate_by_name(impl_->file, object.c_str(), name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT,
                              H5P_DEFAULT);
  if (a >= 0) {
    H5Awrite(a, type, value.c_str());
    H5Aclose(a);
  }
  H5Sclose(space);
  H5Tclose(type);
  if (a < 0) throw std::runtime_error(impl_->path + ": cannot create attribute " + name + " on " + object);
}

void FieldFile::commit() {
  detail::close_part_file(impl_->file, impl_->path);
  std::filesystem::rename(impl_->tmp, impl_->path);
  impl_->committed = true;
}

std::vector<double> read_dataset(const std::string& file, const std::string& dataset, std::vector<std::size_t>* dims) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error(file + ": cannot open");
  hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  if (d < 0) {
    H5Fclose(f);
    throw std::runtime_error(file + ": no dataset " + dataset);
  }
  hid_t space = H5Dget_space(d);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> h(rank);
  H5Sget_simple_extent_dims(space, h.data(), nullptr);
  std::size_t n = 1;
  for (auto v : h) n *= v;
  if (dims) dims->assign(h.begin(), h.end());
  std::vector<double> out(n);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  return out;
}

}  // namespace hemo::io
