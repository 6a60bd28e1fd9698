// Fixed-layout binary point records (PLY binary, PCD binary and binary_compressed), decoded field by
// field: for each field the type switch happens once per block of records, and the inner loop is a
// memcpy load (plus a byte swap for big-endian files) and a store, with no per-point dispatch.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "twin/core/point_cloud.h"

namespace twin::pointio {

enum class ScalarType : std::uint8_t {
  kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kInt64, kUint64, kFloat32, kFloat64
};
std::size_t scalarSize(ScalarType type);
bool isIntegerType(ScalarType type);
const char* scalarTypeName(ScalarType type);  // PLY spelling: "uchar", "float", ...

// What a file field means to us.
enum class PointField : std::uint8_t {
  kX, kY, kZ, kRed, kGreen, kBlue, kRgbPacked, kIntensity, kScan, kRow, kCol, kLabel, kInstance
};
const char* pointFieldName(PointField field);
bool isGridOrIdField(PointField field);  // scan, row, col, label, instance: integers only

// Field `field` of record k lives at data + offset + k * stride.
struct FieldSlot {
  PointField field;
  ScalarType type;
  std::size_t offset = 0;
  std::size_t stride = 0;
};

// A value that cannot be taken (colour outside its range, negative row, float overflow...).
struct BadValue {
  std::size_t record = 0;  // index among the records passed
  PointField field = PointField::kX;
  std::string found;       // the value as text
  std::string expected;
};

// The attributes a set of slots fills.
PointAttributes attributesOf(const std::vector<FieldSlot>& slots);

// Decodes records [0, n) into chunk entries [first, first + n); the chunk must already have room
// and the attributes of the slots. On a bad value returns it (entries from that record on are
// unspecified).
std::optional<BadValue> decodeRecords(const char* data, std::size_t n,
                                      const std::vector<FieldSlot>& slots, bool swap_bytes,
                                      PointCloud& chunk, std::size_t first);

class ByteSource;

// Where a stream of fixed-stride records stopped: all `n` decoded (done == n), the file ended
// after `done` complete records (`bytes_seen` bytes were left), or a bad value (record index
// among the n).
struct RecordStreamResult {
  std::size_t done = 0;
  std::size_t bytes_seen = 0;
  std::optional<BadValue> bad;
};

// Reads n records of `stride` bytes from `source` in blocks of about 4 MB and decodes them into
// chunk entries [first, first + n), consuming what it decodes. PLY binary and PCD binary share it;
// each turns an early end or a bad value into its own message.
RecordStreamResult decodeRecordStream(ByteSource& source, std::size_t stride,
                                      const std::vector<FieldSlot>& slots, bool swap_bytes,
                                      PointCloud& chunk, std::size_t first, std::size_t n);

// Stores `value` at p in little or big endian and returns p + sizeof(T).
template <typename T>
inline char* putScalar(char* p, T value, bool big_endian) {
  if (big_endian != (std::endian::native == std::endian::big)) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    for (std::size_t i = 0; i < sizeof(T); ++i) p[i] = bytes[sizeof(T) - 1 - i];
  } else {
    std::memcpy(p, &value, sizeof(T));
  }
  return p + sizeof(T);
}

}  // namespace twin::pointio
