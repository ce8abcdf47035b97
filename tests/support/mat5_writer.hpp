// Level 5 MAT-file bytes written element by element (MathWorks, "MAT-File Format"), so that
// tests can build files whose declared sizes disagree with their data, as an edited or
// damaged file does. Little-endian unless `big_endian`; synthetic data only.
#pragma once

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace bmds::test::mat5 {

enum : std::uint32_t { kInt8 = 1, kInt32 = 5, kUint32 = 6, kDouble = 9, kMatrix = 14 };
enum : std::uint32_t { kCompressed = 15 };
enum : std::uint8_t { kCellClass = 1, kStructClass = 2, kDoubleClass = 6 };

class Writer {
 public:
  explicit Writer(bool big_endian = false) : big_(big_endian) {}

  /// The 128-byte file header: text, subsystem offset 0, version 0x0100, endian indicator.
  std::string header() const {
    std::string h(128, ' ');
    const std::string text = "MATLAB 5.0 MAT-file, written by a bmds test";
    std::copy(text.begin(), text.end(), h.begin());
    std::fill(h.begin() + 116, h.begin() + 124, '\0');
    h.replace(124, 2, u16(0x0100));
    h.replace(126, 2, big_ ? "MI" : "IM");
    return h;
  }

  /// A tag (type, byte count) and `data`, padded to 8 bytes.
  std::string element(std::uint32_t type, const std::string& data) const {
    std::string out = u32(type) + u32(static_cast<std::uint32_t>(data.size())) + data;
    out.resize((out.size() + 7) / 8 * 8, '\0');
    return out;
  }

  /// An miMATRIX element: flags, dimensions, name, then the class's content elements.
  std::string matrix(std::uint8_t array_class, const std::vector<std::int32_t>& dims,
                     const std::string& name, const std::string& content) const {
    std::string dims_bytes;
    for (const std::int32_t d : dims) dims_bytes += u32(static_cast<std::uint32_t>(d));
    const std::string body = element(kUint32, u32(array_class) + u32(0)) +
                             element(kInt32, dims_bytes) + element(kInt8, name) + content;
    return element(kMatrix, body);
  }

  /// A real double matrix holding `values` (their count may differ from the dims on purpose).
  std::string doubles(const std::vector<std::int32_t>& dims, const std::vector<double>& values,
                      const std::string& name = "") const {
    std::string data;
    for (const double v : values) {
      std::uint64_t bits;
      std::memcpy(&bits, &v, 8);
      data += u64(bits);
    }
    return matrix(kDoubleClass, dims, name, element(kDouble, data));
  }

  /// A cell array: `cells` are miMATRIX elements.
  std::string cell(const std::vector<std::int32_t>& dims, const std::vector<std::string>& cells,
                   const std::string& name = "") const {
    std::string content;
    for (const std::string& c : cells) content += c;
    return matrix(kCellClass, dims, name, content);
  }

  /// A struct array; `values` element-major, in the order of `fields`.
  std::string structure(const std::vector<std::int32_t>& dims,
                        const std::vector<std::string>& fields,
                        const std::vector<std::string>& values,
                        const std::string& name = "") const {
    std::string names;
    for (const std::string& f : fields) {
      std::string padded = f;
      padded.resize(32, '\0');
      names += padded;
    }
    std::string content = element(kInt32, u32(32)) + element(kInt8, names);
    for (const std::string& v : values) content += v;
    return matrix(kStructClass, dims, name, content);
  }

  /// An miCOMPRESSED element holding `inner` deflated by zlib (not padded, as MATLAB writes).
  std::string compressed(const std::string& inner) const {
    uLongf size = compressBound(static_cast<uLong>(inner.size()));
    std::string out(size, '\0');
    if (compress(reinterpret_cast<Bytef*>(out.data()), &size,
                 reinterpret_cast<const Bytef*>(inner.data()),
                 static_cast<uLong>(inner.size())) != Z_OK) {
      throw std::runtime_error("zlib compress failed");
    }
    out.resize(size);
    return u32(kCompressed) + u32(static_cast<std::uint32_t>(out.size())) + out;
  }

 private:
  std::string bytes(std::uint64_t value, int count) const {
    std::string out(static_cast<std::size_t>(count), '\0');
    for (int i = 0; i < count; ++i) {
      const int at = big_ ? count - 1 - i : i;
      out[static_cast<std::size_t>(at)] = static_cast<char>((value >> (8 * i)) & 0xff);
    }
    return out;
  }
  std::string u16(std::uint16_t v) const { return bytes(v, 2); }
  std::string u32(std::uint32_t v) const { return bytes(v, 4); }
  std::string u64(std::uint64_t v) const { return bytes(v, 8); }

  bool big_;
};

}  // namespace bmds::test::mat5
