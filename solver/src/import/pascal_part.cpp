// Pascal-Part annotations: a MATLAB v5 .mat with `anno.objects(i).{class, mask, parts(j)
// .{part_name, mask}}`, read with libmatio after the file's own framing is checked (libmatio
// reads a truncated or corrupted file as zeros without a word: a truncated mask would import
// as a smaller part).
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "import/import_internal.h"
#include <matio.h>
#include <zlib.h>

#include "viewaware/errors.h"
#include "viewaware/file_io.h"

namespace viewaware::internal {

namespace {

constexpr std::uint32_t kMatrixElement = 14;      // miMATRIX
constexpr std::uint32_t kCompressedElement = 15;  // miCOMPRESSED
constexpr size_t kHeaderBytes = 128;
constexpr size_t kMaxInflatedBytes = size_t{1} << 31;

std::uint32_t ReadUint32(const std::string& bytes, size_t at, bool swap) {
  std::uint32_t value = 0;
  std::memcpy(&value, bytes.data() + at, 4);
  return swap ? __builtin_bswap32(value) : value;
}

// Inflates one miCOMPRESSED element's data; throws unless it is one whole zlib stream (its
// checksum right) holding a miMATRIX element.
void CheckCompressedElement(const std::string& path, const std::string& bytes, size_t at,
                            size_t size, bool swap) {
  const std::string where = "the variable at byte " + std::to_string(at - 8);
  if (size > 0xffffffffu) throw InputError(path, "", where + " is larger than 4 GiB");
  z_stream stream{};
  if (inflateInit(&stream) != Z_OK) throw InputError(path, "", "zlib cannot start");
  std::vector<unsigned char> out(1 << 16);
  std::string head;  // the inflated element's first 8 bytes (its tag)
  size_t inflated = 0;
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data() + at));
  stream.avail_in = static_cast<uInt>(size);
  int status = Z_OK;
  while (status == Z_OK && inflated <= kMaxInflatedBytes) {
    stream.next_out = out.data();
    stream.avail_out = static_cast<uInt>(out.size());
    status = inflate(&stream, Z_NO_FLUSH);
    const size_t produced = out.size() - stream.avail_out;
    if (head.size() < 8) {
      head.append(reinterpret_cast<char*>(out.data()), std::min<size_t>(produced, 8 - head.size()));
    }
    inflated += produced;
    if (status == Z_BUF_ERROR && stream.avail_in == 0) break;
  }
  const std::string zlib_message = stream.msg ? stream.msg : "";
  inflateEnd(&stream);
  if (status != Z_STREAM_END) {
    throw InputError(path, "",
                     inflated > kMaxInflatedBytes ? where + " inflates to more than 2 GiB"
                     : zlib_message.empty()
                         ? where + ": its compressed data ends early"
                         : where + ": corrupt compressed data (zlib: " + zlib_message + ")");
  }
  // (Its tag's size is not checked against the inflated size: libmatio writes it 8 bytes
  // larger than the data in some files, and reads them back alike.)
  if (head.size() < 8 || ReadUint32(head, 0, swap) != kMatrixElement) {
    throw InputError(path, "", where + ": its compressed data is not a MATLAB array");
  }
}

// The framing libmatio does not check: a MATLAB v5 header, then elements whose sizes add up
// to the file's, each compressed one a whole zlib stream.
void CheckMatFileIntact(const std::string& path) {
  const std::string bytes = ReadFileToString(path);
  if (bytes.size() < kHeaderBytes || bytes.compare(0, 6, "MATLAB") != 0) {
    throw InputError(path, "", "not a MATLAB .mat file (no 128-byte 'MATLAB' header)");
  }
  const bool swap = bytes.compare(126, 2, "MI") == 0;
  if (!swap && bytes.compare(126, 2, "IM") != 0) {
    throw InputError(path, "", "not a MATLAB v5 .mat file (no endian mark)");
  }
  std::uint16_t version = 0;
  std::memcpy(&version, bytes.data() + 124, 2);
  if (swap) version = __builtin_bswap16(version);
  if (version != 0x0100) {
    throw InputError(path, "", "not a MATLAB v5 .mat file (v7.3 and HDF5 files are not read)");
  }
  for (size_t at = kHeaderBytes; at < bytes.size();) {
    if (bytes.size() - at < 8) {
      throw InputError(path, "", "truncated: a partial tag at byte " + std::to_string(at));
    }
    const std::uint32_t type = ReadUint32(bytes, at, swap);
    size_t size = ReadUint32(bytes, at + 4, swap);
    if (type == kMatrixElement) size = (size + 7) / 8 * 8;
    if (size > bytes.size() - at - 8) {
      throw InputError(path, "",
                       "truncated: the variable at byte " + std::to_string(at) + " needs " +
                           std::to_string(size + 8) + " bytes, the file ends " +
                           std::to_string(bytes.size() - at) + " bytes after it");
    }
    if (type == kCompressedElement) CheckCompressedElement(path, bytes, at + 8, size, swap);
    at += 8 + size;
  }
}

struct MatFileCloser {
  void operator()(mat_t* file) const { Mat_Close(file); }
};
struct MatVarFreer {
  void operator()(matvar_t* var) const { Mat_VarFree(var); }
};

size_t ElementCount(const matvar_t& var) {
  size_t count = 1;
  for (int i = 0; i < var.rank; ++i) count *= var.dims[i];
  return var.rank > 0 ? count : 0;
}

std::string Indexed(const std::string& field, size_t index) {
  return field + "(" + std::to_string(index + 1) + ")";
}

// A struct array's element count; throws unless `var` is one (an empty array of any class is
// a struct array of none).
size_t StructCount(const std::string& path, const std::string& field, const matvar_t* var) {
  if (!var) throw InputError(path, field, "missing");
  const size_t count = ElementCount(*var);
  if (count == 0) return 0;
  if (var->class_type != MAT_C_STRUCT || !var->data) {
    throw InputError(path, field, "expected a struct array");
  }
  return count;
}

matvar_t* Field(const std::string& path, const std::string& field, matvar_t* var, const char* name,
                size_t index) {
  matvar_t* value = Mat_VarGetStructFieldByName(var, name, index);
  if (!value) throw InputError(path, Indexed(field, index) + "." + name, "missing");
  return value;
}

std::string TextOf(const std::string& path, const std::string& field, const matvar_t* var) {
  const size_t count = ElementCount(*var);
  const bool one_row = var->rank == 2 && (var->dims[0] == 1 || count == 0);
  if (var->class_type != MAT_C_CHAR || !one_row || (count > 0 && !var->data) ||
      (var->data_size != 1 && var->data_size != 2) || var->nbytes < count * var->data_size) {
    throw InputError(path, field, "expected a row of text");
  }
  std::string text;
  for (size_t i = 0; i < count; ++i) {
    const auto* data = static_cast<const std::uint8_t*>(var->data);
    const unsigned code = var->data_size == 1 ? data[i] : data[2 * i] | (data[2 * i + 1] << 8);
    if (code == 0 || code > 0x7e) throw InputError(path, field, "expected ASCII text");
    text.push_back(static_cast<char>(code));
  }
  return text;
}

std::string ClassName(matio_classes class_type) {
  static const char* const kNames[] = {
      "empty", "cell",  "struct", "object", "char",   "sparse", "double", "single",   "int8",
      "uint8", "int16", "uint16", "int32",  "uint32", "int64",  "uint64", "function", "opaque"};
  const int index = static_cast<int>(class_type);
  return index >= 0 && index < 18 ? kNames[index] : "unknown";
}

// An H x W uint8 (or logical) MATLAB array, column-major, as a patch of its non-zero pixels.
Patch MaskOf(const std::string& path, const std::string& field, const matvar_t* var,
             const PartSource& source) {
  if (var->class_type != MAT_C_UINT8 || var->rank != 2 || var->isComplex || var->data_size != 1) {
    const std::string rank = var->rank == 2 ? "" : "rank-" + std::to_string(var->rank) + " ";
    throw InputError(path, field,
                     "expected an H x W uint8 mask, got a " + rank + ClassName(var->class_type) +
                         (var->isComplex ? " complex" : "") + " array");
  }
  const size_t height = var->dims[0], width = var->dims[1];
  CheckMaskSize(path, field, static_cast<int>(std::min<size_t>(width, 1 << 30)),
                static_cast<int>(std::min<size_t>(height, 1 << 30)), source);
  if (!var->data || var->nbytes < width * height) throw InputError(path, field, "no mask data");
  cv::Mat mask(static_cast<int>(height), static_cast<int>(width), CV_8UC1);
  const auto* data = static_cast<const std::uint8_t*>(var->data);
  for (size_t x = 0; x < width; ++x) {
    for (size_t y = 0; y < height; ++y) mask.at<std::uint8_t>(y, x) = data[x * height + y];
  }
  return PatchOfMask(mask);
}

void ReadParts(const std::string& path, const std::string& object_field, matvar_t* parts,
               PartSource* source, SourceObject* object) {
  const std::string parts_field = object_field + ".parts";
  const size_t count = StructCount(path, parts_field, parts);
  for (size_t j = 0; j < count; ++j) {
    SourcePart part;
    part.field = Indexed(parts_field, j);
    part.name =
        TextOf(path, part.field + ".part_name", Field(path, parts_field, parts, "part_name", j));
    part.mask =
        MaskOf(path, part.field + ".mask", Field(path, parts_field, parts, "mask", j), *source);
    object->parts.push_back(std::move(part));
  }
}

}  // namespace

PartSource ReadPascalPart(const std::string& mat_path, const std::vector<std::string>& classes) {
  PartSource source;
  source.origin = mat_path;
  source.stem = std::filesystem::path(mat_path).stem().string();
  CheckMatFileIntact(mat_path);
  ReadPhotoSize(mat_path, std::filesystem::path(mat_path).replace_extension(".jpg").string(),
                &source);
  const std::unique_ptr<mat_t, MatFileCloser> file(Mat_Open(mat_path.c_str(), MAT_ACC_RDONLY));
  if (!file) throw InputError(mat_path, "", "libmatio cannot open it");
  const std::unique_ptr<matvar_t, MatVarFreer> anno(Mat_VarRead(file.get(), "anno"));
  if (!anno) throw InputError(mat_path, "anno", "no such variable (not a Pascal-Part annotation)");
  if (StructCount(mat_path, "anno", anno.get()) != 1) {
    throw InputError(mat_path, "anno", "expected one struct");
  }
  matvar_t* objects = Mat_VarGetStructFieldByName(anno.get(), "objects", 0);
  const size_t count = StructCount(mat_path, "anno.objects", objects);
  for (size_t i = 0; i < count; ++i) {
    SourceObject object;
    object.field = Indexed("anno.objects", i);
    object.class_name = TextOf(mat_path, object.field + ".class",
                               Field(mat_path, "anno.objects", objects, "class", i));
    object.wanted = std::find(classes.begin(), classes.end(), object.class_name) != classes.end();
    if (object.wanted) {
      ReadParts(mat_path, object.field, Field(mat_path, "anno.objects", objects, "parts", i),
                &source, &object);
    }
    source.objects.push_back(std::move(object));
  }
  return source;
}

}  // namespace viewaware::internal
