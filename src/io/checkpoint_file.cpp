#include "checkpoint_file.hpp"

#include <hdf5.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>

#include "hemo/io/json_section.hpp"
#include "hemo/io/output_files.hpp"
#include "hdf5_part_file.hpp"

namespace hemo::io {

namespace {

struct TypeInfo {
  hid_t memory, file;
  H5T_class_t cls;
  std::size_t size;
  const char* name;
};

TypeInfo info(CheckpointType t) {
  switch (t) {
    case CheckpointType::F64: return {H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, H5T_FLOAT, 8, "8-byte float"};
    case CheckpointType::F32: return {H5T_NATIVE_FLOAT, H5T_IEEE_F32LE, H5T_FLOAT, 4, "4-byte float"};
    case CheckpointType::I64: return {H5T_NATIVE_INT64, H5T_STD_I64LE, H5T_INTEGER, 8, "8-byte integer"};
    case CheckpointType::U8: return {H5T_NATIVE_UINT8, H5T_STD_U8LE, H5T_INTEGER, 1, "1-byte integer"};
    case CheckpointType::Text: break;
  }
  return {H5T_C_S1, H5T_C_S1, H5T_STRING, 0, "text"};
}

// Closes an HDF5 identifier at the end of a scope.
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

// A link creation property list that makes the missing groups on the way to an object.
hid_t intermediate_groups() {
  hid_t p = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(p, 1);
  return p;
}

// H5Ocopy of one group between two open files, replacing the group in the target if it is there.
bool copy_group(hid_t from, hid_t to, const std::string& group) {
  if (H5Lexists(from, group.c_str(), H5P_DEFAULT) <= 0) return true;
  if (H5Lexists(to, group.c_str(), H5P_DEFAULT) > 0) H5Ldelete(to, group.c_str(), H5P_DEFAULT);
  Handle lcpl{intermediate_groups(), H5Pclose};
  return H5Ocopy(from, group.c_str(), to, group.c_str(), H5P_DEFAULT, lcpl.id) >= 0;
}

}  // namespace

struct CheckpointWriter::Impl {
  std::string path, tmp;
  hid_t file = -1;
  bool committed = false;
};

CheckpointWriter::CheckpointWriter(std::string path) : impl_(std::make_unique<Impl>()) {
  impl_->path = std::move(path);
  impl_->tmp = impl_->path + ".part";
  impl_->file = detail::create_part_file(impl_->path, impl_->tmp, "the checkpoint file");
}

CheckpointWriter::~CheckpointWriter() {
  if (impl_->file >= 0) H5Fclose(impl_->file);
  if (!impl_->committed) std::remove(impl_->tmp.c_str());
}

const std::string& CheckpointWriter::path() const { return impl_->path; }

void CheckpointWriter::write_raw(const std::string& dataset, CheckpointType type, std::size_t count,
                                 const void* data, bool array) {
  const TypeInfo t = info(type);
  const hsize_t n = count;
  Handle space{array ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_SCALAR), H5Sclose};
  Handle lcpl{intermediate_groups(), H5Pclose};
  Handle set{H5Dcreate2(impl_->file, dataset.c_str(), t.file, space.id, lcpl.id, H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose};
  if (set.id < 0) throw std::runtime_error(impl_->path + ": cannot create dataset " + dataset);
  errno = 0;
  if (count > 0 && H5Dwrite(set.id, t.memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw std::runtime_error(write_failure(impl_->path, errno) + " (dataset " + dataset + ")");
}

void CheckpointWriter::write_text(const std::string& dataset, const std::string& text) {
  Handle type{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(type.id, text.size() + 1);
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle lcpl{intermediate_groups(), H5Pclose};
  Handle set{H5Dcreate2(impl_->file, dataset.c_str(), type.id, space.id, lcpl.id, H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose};
  if (set.id < 0 || H5Dwrite(set.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.c_str()) < 0)
    throw std::runtime_error(impl_->path + ": cannot write dataset " + dataset);
}

void CheckpointWriter::copy_group_from(const std::string& source_file, const std::string& group) {
  std::error_code ec;
  if (!std::filesystem::exists(source_file, ec)) return;
  Handle from{H5Fopen(source_file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (from.id < 0) throw std::runtime_error(source_file + ": cannot open to copy " + group + " into the checkpoint");
  // HDF5 crashes inside H5Ocopy when the device fills during the copy, so the space is checked first: the source
  // is flushed (it is typically the open fields.h5.part, shared with its io::FieldFile), and its size on disk,
  // which bounds the group's, must fit beside this file's own content with 1 MB to spare.
  errno = 0;
  if (H5Fflush(from.id, H5F_SCOPE_LOCAL) < 0) throw std::runtime_error(write_failure(source_file, errno));
  errno = 0;
  if (H5Fflush(impl_->file, H5F_SCOPE_LOCAL) < 0) throw std::runtime_error(write_failure(impl_->path, errno));
  const auto source_bytes = std::filesystem::file_size(source_file, ec);
  std::filesystem::path dir = std::filesystem::path(impl_->path).parent_path();
  const auto space = std::filesystem::space(dir.empty() ? "." : dir, ec);
  if (!ec && space.available < source_bytes + (1u << 20)) throw std::runtime_error(write_failure(impl_->path, ENOSPC));
  if (!copy_group(from.id, impl_->file, group))
    throw std::runtime_error(impl_->path + ": cannot copy " + group + " from " + source_file);
}

void CheckpointWriter::commit() {
  detail::close_part_file(impl_->file, impl_->path);
  std::filesystem::rename(impl_->tmp, impl_->path);  // atomic: a reader sees the old or the new checkpoint
  impl_->committed = true;
}

struct CheckpointReader::Impl {
  std::string path;
  hid_t file = -1;
};

CheckpointReader::CheckpointReader(std::string path) : impl_(std::make_unique<Impl>()) {
  impl_->path = std::move(path);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::error_code ec;
  if (!std::filesystem::exists(impl_->path, ec)) fail("no such checkpoint file");
  if (std::filesystem::is_directory(impl_->path, ec)) fail("is a directory, not a checkpoint file");
  if (H5Fis_hdf5(impl_->path.c_str()) <= 0) fail("not a checkpoint (not an HDF5 file)");
  impl_->file = H5Fopen(impl_->path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (impl_->file < 0) fail("cannot open the checkpoint (truncated or damaged HDF5 file?)");
}

CheckpointReader::~CheckpointReader() {
  if (impl_->file >= 0) H5Fclose(impl_->file);
}

const std::string& CheckpointReader::path() const { return impl_->path; }

void CheckpointReader::fail(const std::string& what) const { throw CaseError(one_line(impl_->path + ": " + what)); }

void CheckpointReader::fail_size(const std::string& dataset, std::size_t got, std::size_t expected) const {
  fail(dataset + " holds " + std::to_string(got) + " values, this run needs " + std::to_string(expected));
}

bool CheckpointReader::exists(const std::string& object) const {
  // H5Lexists needs every parent to exist: walk the path level by level.
  std::size_t pos = 0;
  while ((pos = object.find('/', pos + 1)) != std::string::npos)
    if (H5Lexists(impl_->file, object.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(impl_->file, object.c_str(), H5P_DEFAULT) > 0;
}

std::size_t CheckpointReader::count(const std::string& dataset, CheckpointType type) const {
  if (!exists(dataset)) fail("no dataset " + dataset + " (not a hemo checkpoint, or one of another format)");
  Handle set{H5Dopen2(impl_->file, dataset.c_str(), H5P_DEFAULT), H5Dclose};
  if (set.id < 0) fail("cannot open dataset " + dataset);
  Handle stored{H5Dget_type(set.id), H5Tclose};
  const TypeInfo want = info(type);
  const H5T_class_t cls = H5Tget_class(stored.id);
  const std::size_t size = H5Tget_size(stored.id);
  if (cls != want.cls || (type != CheckpointType::Text && size != want.size)) {
    const std::string got = cls == H5T_FLOAT ? std::to_string(size) + "-byte float"
                            : cls == H5T_INTEGER ? std::to_string(size) + "-byte integer"
                            : cls == H5T_STRING ? "text" : "another type";
    fail(dataset + " is stored as " + got + ", expected " + want.name);
  }
  Handle space{H5Dget_space(set.id), H5Sclose};
  return std::size_t(H5Sget_simple_extent_npoints(space.id));
}

void CheckpointReader::read_raw(const std::string& dataset, CheckpointType type, std::size_t n, void* data) const {
  if (n == 0) return;
  Handle set{H5Dopen2(impl_->file, dataset.c_str(), H5P_DEFAULT), H5Dclose};
  if (H5Dread(set.id, info(type).memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail("cannot read dataset " + dataset + " (damaged file?)");
}

double CheckpointReader::number(const std::string& dataset) const { return read<double>(dataset, 1)[0]; }
long CheckpointReader::integer(const std::string& dataset) const { return long(read<std::int64_t>(dataset, 1)[0]); }

std::string CheckpointReader::text(const std::string& dataset) const {
  count(dataset, CheckpointType::Text);
  Handle set{H5Dopen2(impl_->file, dataset.c_str(), H5P_DEFAULT), H5Dclose};
  Handle type{H5Dget_type(set.id), H5Tclose};
  if (H5Tis_variable_str(type.id) > 0) fail(dataset + " is a variable-length string (not written by hemo)");
  std::string buf(H5Tget_size(type.id), '\0');
  if (H5Dread(set.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
    fail("cannot read dataset " + dataset + " (damaged file?)");
  buf.resize(buf.find('\0') == std::string::npos ? buf.size() : buf.find('\0'));
  return buf;
}

void CheckpointReader::copy_group_to(const std::string& group, const std::string& target_file) const {
  // The target is typically held open by an io::FieldFile: this second open shares HDF5's open file, so the
  // copied objects are visible through both handles.
  Handle to{H5Fopen(target_file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose};
  if (to.id < 0) throw std::runtime_error(target_file + ": cannot open to copy " + group + " from the checkpoint");
  if (!copy_group(impl_->file, to.id, group))
    throw std::runtime_error(target_file + ": cannot copy " + group + " from " + impl_->path);
}

}  // namespace hemo::io
