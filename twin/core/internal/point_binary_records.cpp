#include "twin/core/internal/point_binary_records.h"

#include "twin/core/internal/point_byte_source.h"

#include <cfloat>
#include <charconv>
#include <cmath>
#include <limits>
#include <type_traits>

namespace twin::pointio {

std::size_t scalarSize(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8:
    case ScalarType::kUint8: return 1;
    case ScalarType::kInt16:
    case ScalarType::kUint16: return 2;
    case ScalarType::kInt32:
    case ScalarType::kUint32:
    case ScalarType::kFloat32: return 4;
    case ScalarType::kInt64:
    case ScalarType::kUint64:
    case ScalarType::kFloat64: return 8;
  }
  return 0;
}

bool isIntegerType(ScalarType type) {
  return type != ScalarType::kFloat32 && type != ScalarType::kFloat64;
}

const char* scalarTypeName(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8: return "char";
    case ScalarType::kUint8: return "uchar";
    case ScalarType::kInt16: return "short";
    case ScalarType::kUint16: return "ushort";
    case ScalarType::kInt32: return "int";
    case ScalarType::kUint32: return "uint";
    case ScalarType::kInt64: return "int64";
    case ScalarType::kUint64: return "uint64";
    case ScalarType::kFloat32: return "float";
    case ScalarType::kFloat64: return "double";
  }
  return "?";
}

const char* pointFieldName(PointField field) {
  switch (field) {
    case PointField::kX: return "x";
    case PointField::kY: return "y";
    case PointField::kZ: return "z";
    case PointField::kRed: return "red";
    case PointField::kGreen: return "green";
    case PointField::kBlue: return "blue";
    case PointField::kRgbPacked: return "rgb";
    case PointField::kIntensity: return "intensity";
    case PointField::kScan: return "scan";
    case PointField::kRow: return "row";
    case PointField::kCol: return "col";
    case PointField::kLabel: return "label";
    case PointField::kInstance: return "instance";
  }
  return "?";
}

bool isGridOrIdField(PointField f) {
  return f == PointField::kScan || f == PointField::kRow || f == PointField::kCol ||
         f == PointField::kLabel || f == PointField::kInstance;
}

PointAttributes attributesOf(const std::vector<FieldSlot>& slots) {
  PointAttributes a;
  for (const FieldSlot& s : slots) {
    switch (s.field) {
      case PointField::kRed:
      case PointField::kGreen:
      case PointField::kBlue:
      case PointField::kRgbPacked: a.colors = true; break;
      case PointField::kIntensity: a.intensity = true; break;
      case PointField::kScan:
      case PointField::kRow:
      case PointField::kCol: a.grid_index = true; break;
      case PointField::kLabel: a.labels = true; break;
      case PointField::kInstance: a.instances = true; break;
      default: break;
    }
  }
  return a;
}

namespace {

template <std::size_t N>
struct UintOfSize;
template <> struct UintOfSize<2> { using type = std::uint16_t; };
template <> struct UintOfSize<4> { using type = std::uint32_t; };
template <> struct UintOfSize<8> { using type = std::uint64_t; };

inline std::uint16_t byteSwap(std::uint16_t v) { return __builtin_bswap16(v); }
inline std::uint32_t byteSwap(std::uint32_t v) { return __builtin_bswap32(v); }
inline std::uint64_t byteSwap(std::uint64_t v) { return __builtin_bswap64(v); }

template <typename T, bool Swap>
inline T load(const char* p) {
  T v;
  if constexpr (!Swap || sizeof(T) == 1) {
    std::memcpy(&v, p, sizeof(T));
  } else {
    typename UintOfSize<sizeof(T)>::type u;
    std::memcpy(&u, p, sizeof(T));
    u = byteSwap(u);
    std::memcpy(&v, &u, sizeof(T));
  }
  return v;
}

// fn(k, value) -> bool (false: stop). Instantiated per file type, so the loop body is fixed.
template <typename T, bool Swap, typename Fn>
inline bool loop(const char* base, std::size_t stride, std::size_t n, Fn& fn) {
  for (std::size_t k = 0; k < n; ++k) {
    if (!fn(k, load<T, Swap>(base + k * stride))) return false;
  }
  return true;
}

template <bool Swap, typename Fn>
bool visit(ScalarType type, const char* base, std::size_t stride, std::size_t n, Fn& fn) {
  switch (type) {
    case ScalarType::kInt8: return loop<std::int8_t, Swap>(base, stride, n, fn);
    case ScalarType::kUint8: return loop<std::uint8_t, Swap>(base, stride, n, fn);
    case ScalarType::kInt16: return loop<std::int16_t, Swap>(base, stride, n, fn);
    case ScalarType::kUint16: return loop<std::uint16_t, Swap>(base, stride, n, fn);
    case ScalarType::kInt32: return loop<std::int32_t, Swap>(base, stride, n, fn);
    case ScalarType::kUint32: return loop<std::uint32_t, Swap>(base, stride, n, fn);
    case ScalarType::kInt64: return loop<std::int64_t, Swap>(base, stride, n, fn);
    case ScalarType::kUint64: return loop<std::uint64_t, Swap>(base, stride, n, fn);
    case ScalarType::kFloat32: return loop<float, Swap>(base, stride, n, fn);
    case ScalarType::kFloat64: return loop<double, Swap>(base, stride, n, fn);
  }
  return true;
}

template <typename V>
std::string valueText(V v) {
  char buf[40];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

template <bool Swap>
std::optional<BadValue> decodeSlot(const FieldSlot& s, const char* data, std::size_t n,
                                   PointCloud& c, std::size_t first) {
  const char* base = data + s.offset;
  std::optional<BadValue> bad;
  auto fail = [&](std::size_t k, std::string found, const char* expected) {
    bad = BadValue{k, s.field, std::move(found), expected};
    return false;
  };
  switch (s.field) {
    case PointField::kX:
    case PointField::kY:
    case PointField::kZ: {
      const int axis = s.field == PointField::kX ? 0 : s.field == PointField::kY ? 1 : 2;
      Eigen::Vector3f* out = c.positions.data() + first;
      auto fn = [&](std::size_t k, auto v) {
        if constexpr (std::is_same_v<decltype(v), double>) {
          if (std::fabs(v) > double(FLT_MAX) && std::isfinite(v)) {
            return fail(k, valueText(v), "a coordinate within float range");
          }
        }
        out[k][axis] = static_cast<float>(v);
        return true;
      };
      visit<Swap>(s.type, base, s.stride, n, fn);
      break;
    }
    case PointField::kRed:
    case PointField::kGreen:
    case PointField::kBlue: {
      const int ch = s.field == PointField::kRed ? 0 : s.field == PointField::kGreen ? 1 : 2;
      Rgb8* out = c.colors.data() + first;
      auto fn = [&](std::size_t k, auto v) {
        using V = decltype(v);
        if constexpr (std::is_floating_point_v<V>) {
          // Float colours are 0..1 (PLY convention of e.g. Open3D); rounded to 8 bits.
          if (!(v >= V(0) && v <= V(1))) return fail(k, valueText(v), "a colour in 0..1");
          out[k][ch] = static_cast<std::uint8_t>(std::lround(double(v) * 255.0));
        } else if constexpr (std::is_same_v<V, std::uint8_t>) {
          out[k][ch] = v;
        } else if constexpr (std::is_same_v<V, std::uint16_t>) {
          out[k][ch] = static_cast<std::uint8_t>(v >> 8);  // 16-bit colours (LAS-derived files)
        } else {
          if (v < 0 || v > 255) return fail(k, valueText(v), "a colour in 0..255");
          out[k][ch] = static_cast<std::uint8_t>(v);
        }
        return true;
      };
      visit<Swap>(s.type, base, s.stride, n, fn);
      break;
    }
    case PointField::kRgbPacked: {
      // PCL packs 0x00RRGGBB into the bits of a float (or uint32) field.
      Rgb8* out = c.colors.data() + first;
      auto fn = [&](std::size_t k, auto v) {
        if constexpr (sizeof(v) == 4) {
          std::uint32_t bits;
          std::memcpy(&bits, &v, 4);
          out[k] = Rgb8{std::uint8_t(bits >> 16), std::uint8_t(bits >> 8), std::uint8_t(bits)};
        }
        return true;
      };
      visit<Swap>(s.type, base, s.stride, n, fn);
      break;
    }
    case PointField::kIntensity: {
      float* out = c.intensity.data() + first;
      auto fn = [&](std::size_t k, auto v) {
        out[k] = static_cast<float>(v);
        return true;
      };
      visit<Swap>(s.type, base, s.stride, n, fn);
      break;
    }
    case PointField::kScan:
    case PointField::kRow:
    case PointField::kCol:
    case PointField::kLabel:
    case PointField::kInstance: {
      std::int32_t* out = s.field == PointField::kScan    ? c.scan_index.data()
                          : s.field == PointField::kRow   ? c.row.data()
                          : s.field == PointField::kCol   ? c.col.data()
                          : s.field == PointField::kLabel ? c.label.data()
                                                          : c.instance.data();
      out += first;
      const bool grid = s.field == PointField::kScan || s.field == PointField::kRow ||
                        s.field == PointField::kCol;
      auto fn = [&](std::size_t k, auto v) {
        using V = decltype(v);
        if constexpr (std::is_integral_v<V>) {
          const bool too_big = std::is_unsigned_v<V>
                                   ? std::uint64_t(v) > std::uint64_t(INT32_MAX)
                                   : (std::int64_t(v) > INT32_MAX || std::int64_t(v) < INT32_MIN);
          if (too_big) return fail(k, valueText(v), "a 32-bit integer");
          if (grid && std::int64_t(v) < 0) return fail(k, valueText(v), "a non-negative index");
          out[k] = static_cast<std::int32_t>(v);
        } else {
          return fail(k, valueText(v), "an integer");  // headers reject float types already
        }
        return true;
      };
      visit<Swap>(s.type, base, s.stride, n, fn);
      break;
    }
  }
  return bad;
}

}  // namespace

std::optional<BadValue> decodeRecords(const char* data, std::size_t n,
                                      const std::vector<FieldSlot>& slots, bool swap_bytes,
                                      PointCloud& chunk, std::size_t first) {
  // Blocks of records small enough to stay in L1/L2 while every field is decoded from them.
  constexpr std::size_t kBlock = 2048;
  for (std::size_t b = 0; b < n; b += kBlock) {
    const std::size_t m = std::min(kBlock, n - b);
    for (const FieldSlot& s : slots) {
      FieldSlot shifted = s;
      shifted.offset += b * s.stride;
      std::optional<BadValue> bad =
          swap_bytes ? decodeSlot<true>(shifted, data, m, chunk, first + b)
                     : decodeSlot<false>(shifted, data, m, chunk, first + b);
      if (bad) {
        bad->record += b;
        return bad;
      }
    }
  }
  return std::nullopt;
}

RecordStreamResult decodeRecordStream(ByteSource& source, std::size_t stride,
                                      const std::vector<FieldSlot>& slots, bool swap_bytes,
                                      PointCloud& chunk, std::size_t first, std::size_t n) {
  RecordStreamResult result;
  while (result.done < n) {
    const std::size_t want =
        std::min<std::size_t>((n - result.done) * stride, std::max<std::size_t>(stride, 4u << 20));
    const std::string_view buf = source.peek(want);
    const std::size_t k = std::min(n - result.done, buf.size() / stride);
    if (k == 0) {
      result.bytes_seen = buf.size();
      return result;
    }
    if (auto bad = decodeRecords(buf.data(), k, slots, swap_bytes, chunk, first + result.done)) {
      bad->record += result.done;
      result.bad = std::move(bad);
      return result;
    }
    source.consume(k * stride);
    result.done += k;
  }
  return result;
}

}  // namespace twin::pointio
