#include "mat5.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstring>

#include "bmds/model/input_error.hpp"
#include "bmds/model/printable.hpp"
#include "bmds/trainer/input_limits.hpp"

namespace bmds::trainer::mat5 {
namespace {

// Data types of the format (miINT8 ...).
constexpr std::uint32_t kInt8 = 1, kUint8 = 2, kInt16 = 3, kUint16 = 4, kInt32 = 5, kUint32 = 6,
                        kSingle = 7, kDouble = 9, kInt64 = 12, kUint64 = 13, kMatrix = 14,
                        kCompressed = 15;

// Bytes per value of a numeric data type; 0 for the others.
std::size_t type_size(std::uint32_t type) {
  switch (type) {
    case kInt8:
    case kUint8:
      return 1;
    case kInt16:
    case kUint16:
      return 2;
    case kInt32:
    case kUint32:
    case kSingle:
      return 4;
    case kDouble:
    case kInt64:
    case kUint64:
      return 8;
    default:
      return 0;
  }
}

bool host_is_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

// `size` bytes at `p`, reversed when the file's byte order is not the machine's.
void load(const char* p, std::size_t size, bool swap, void* out) {
  auto* bytes = static_cast<unsigned char*>(out);
  std::memcpy(bytes, p, size);
  if (swap) {
    for (std::size_t i = 0; i < size / 2; ++i) std::swap(bytes[i], bytes[size - 1 - i]);
  }
}

template <typename T>
T load_as(const char* p, bool swap) {
  T value;
  load(p, sizeof value, swap, &value);
  return value;
}

// One data element: its type and its bytes (without padding).
struct Element {
  std::uint32_t type = 0;
  std::string_view data;
  std::size_t offset = 0;  ///< of its tag, in the buffer it came from
};

class Parser {
 public:
  Parser(const std::string& path, bool swap) : path_(path), swap_(swap) {}

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw model::InputError(path_, 0, field, problem + where_);
  }

  std::string at(std::size_t offset) const { return "at byte " + std::to_string(offset); }

  // The element whose tag starts at `pos` of `buf`; moves `pos` past it and its padding
  // (8-byte alignment, except after compressed elements; a last element may omit it).
  Element next(std::string_view buf, std::size_t& pos, const std::string& field) const {
    Element e;
    e.offset = pos;
    const std::size_t left = buf.size() - pos;
    if (left < 8) {
      fail(field, "truncated: " + std::to_string(left) + " byte(s) " + at(pos) +
                      " are not a complete data element (a tag needs 8)");
    }
    const auto word = load_as<std::uint32_t>(buf.data() + pos, swap_);
    if ((word >> 16) != 0) {  // small data element: size and type in 4 bytes, data in the other 4
      e.type = word & 0xffffu;
      const std::uint32_t size = word >> 16;
      if (size > 4) {
        fail(field, "a small data element " + at(pos) + " declares " + std::to_string(size) +
                        " bytes (at most 4)");
      }
      e.data = buf.substr(pos + 4, size);
      pos += 8;
      return e;
    }
    e.type = word;
    const auto size = load_as<std::uint32_t>(buf.data() + pos + 4, swap_);
    if (size > left - 8) {
      fail(field, "truncated: the data element " + at(pos) + " needs " + std::to_string(size) +
                      " bytes, " + std::to_string(left - 8) + " are left");
    }
    e.data = buf.substr(pos + 8, size);
    const std::size_t padded = e.type == kCompressed ? size : (std::size_t{size} + 7) / 8 * 8;
    pos += 8 + std::min(padded, left - 8);
    return e;
  }

  Element expect(std::string_view buf, std::size_t& pos, std::uint32_t type, const char* what,
                 const std::string& field) const {
    if (pos >= buf.size()) fail(field, std::string("array ends before its ") + what);
    Element e = next(buf, pos, field);
    if (e.type != type) {
      fail(field, std::string("the ") + what + " element " + at(e.offset) + " has data type " +
                      std::to_string(e.type) + ", expected " + std::to_string(type));
    }
    return e;
  }

  // The array stored in an miMATRIX element's bytes. `field` names it MATLAB-style.
  Array matrix(std::string_view buf, const std::string& field, int depth, bool top_level) {
    Array out;
    out.swap_bytes = swap_;
    if (depth > kMaxMatDepth) {
      fail(field, "nested deeper than " + std::to_string(kMaxMatDepth) + " arrays (the limit)");
    }
    if (++arrays_ > kMaxMatArrays) {
      fail(field, "holds more than " + std::to_string(kMaxMatArrays) + " arrays (the limit)");
    }
    if (buf.empty()) return out;  // kEmpty
    std::size_t pos = 0;
    const Element flags = expect(buf, pos, kUint32, "array flags", field);
    if (flags.data.size() != 8)
      fail(field, "array flags of " + std::to_string(flags.data.size()) + " bytes (expected 8)");
    const auto word = load_as<std::uint32_t>(flags.data.data(), swap_);
    out.array_class = static_cast<ArrayClass>(word & 0xffu);
    out.is_complex = (word & 0x800u) != 0;
    out.is_logical = (word & 0x200u) != 0;
    const Element dims = expect(buf, pos, kInt32, "dimensions", field);
    const std::size_t rank = dims.data.size() / 4;
    if (dims.data.size() % 4 != 0 || rank < 2 || rank > 32) {
      fail(field, "dimensions element of " + std::to_string(dims.data.size()) +
                      " bytes (expected 2 to 32 int32 values)");
    }
    for (std::size_t i = 0; i < rank; ++i) {
      const auto n = load_as<std::int32_t>(dims.data.data() + 4 * i, swap_);
      if (n < 0) fail(field, "negative dimension " + std::to_string(n));
      out.dims.push_back(static_cast<std::uint64_t>(n));
    }
    const Element name = expect(buf, pos, kInt8, "array name", field);
    if (top_level) out.name = std::string(name.data.substr(0, name.data.find('\0')));
    const std::string here = top_level ? out.name : field;
    const std::uint64_t count = checked_count(out.dims, here);
    switch (out.array_class) {
      case ArrayClass::kCell:
        cells(buf, pos, count, here, depth, out);
        break;
      case ArrayClass::kStruct:
        structs(buf, pos, count, here, depth, out);
        break;
      default:
        if (out.array_class >= ArrayClass::kDouble && out.array_class <= ArrayClass::kUint64) {
          numeric(buf, pos, count, here, out);
        }
        // char, sparse, object, function, opaque: kept as a class name for messages
    }
    return out;
  }

  std::uint64_t checked_count(const std::vector<std::uint64_t>& dims,
                              const std::string& field) const {
    std::uint64_t n = 1;
    for (const std::uint64_t d : dims) {
      if (__builtin_mul_overflow(n, d, &n)) fail(field, "dimensions overflow 64 bits");
    }
    return n;
  }

  // Declared sizes are compared with the bytes that must hold them before anything is reserved.
  void numeric(std::string_view buf, std::size_t& pos, std::uint64_t count,
               const std::string& field, Array& out) const {
    if (pos >= buf.size()) fail(field, "array ends before its data");
    const Element real = next(buf, pos, field);
    const std::size_t size = type_size(real.type);
    if (size == 0) {
      fail(field, "numeric data of data type " + std::to_string(real.type) + " " + at(real.offset) +
                      " (not a numeric type)");
    }
    if (count > real.data.size() / size || count * size != real.data.size()) {
      fail(field, "declares " + shape(out.dims) + " = " + std::to_string(count) + " values of " +
                      std::to_string(size) + " byte(s), its data " + at(real.offset) + " holds " +
                      std::to_string(real.data.size()) + " bytes");
    }
    out.data_type = real.type;
    out.data = real.data;
  }

  void cells(std::string_view buf, std::size_t& pos, std::uint64_t count, const std::string& field,
             int depth, Array& out) {
    const std::size_t room = (buf.size() - pos) / 8;  // every cell is at least an 8-byte tag
    if (count > room) {
      fail(field, "declares " + shape(out.dims) + " = " + std::to_string(count) +
                      " cells, its data has room for at most " + std::to_string(room));
    }
    out.children.reserve(static_cast<std::size_t>(count));
    for (std::uint64_t i = 0; i < count; ++i) {
      const std::string name = field + "{" + std::to_string(i + 1) + "}";
      const Element cell = expect(buf, pos, kMatrix, "cell", name);
      out.children.push_back(matrix(cell.data, name, depth + 1, false));
    }
  }

  void structs(std::string_view buf, std::size_t& pos, std::uint64_t count,
               const std::string& field, int depth, Array& out) {
    const Element length = expect(buf, pos, kInt32, "field name length", field);
    if (length.data.size() != 4) fail(field, "field name length is not one int32");
    const auto name_length = load_as<std::int32_t>(length.data.data(), swap_);
    if (name_length < 1 || name_length > 64) {
      fail(field, "field name length " + std::to_string(name_length) + " (expected 1 to 64)");
    }
    const Element names = expect(buf, pos, kInt8, "field names", field);
    const auto step = static_cast<std::size_t>(name_length);
    if (names.data.size() % step != 0) {
      fail(field, "field names of " + std::to_string(names.data.size()) +
                      " bytes, not a multiple of the name length " + std::to_string(step));
    }
    const std::size_t fields = names.data.size() / step;
    for (std::size_t f = 0; f < fields; ++f) {
      const std::string_view n = names.data.substr(f * step, step);
      out.field_names.emplace_back(n.substr(0, n.find('\0')));
    }
    const std::size_t room = (buf.size() - pos) / 8;
    if (fields > 0 && count > room / fields) {
      fail(field, "declares " + shape(out.dims) + " = " + std::to_string(count) + " structs of " +
                      std::to_string(fields) + " fields, its data has room for at most " +
                      std::to_string(room) + " arrays");
    }
    if (fields == 0) return;  // no data to read, however many structs it declares
    out.children.reserve(static_cast<std::size_t>(count * fields));
    for (std::uint64_t i = 0; i < count; ++i) {
      for (std::size_t f = 0; f < fields; ++f) {
        const std::string name = (count == 1 ? field : field + "(" + std::to_string(i + 1) + ")") +
                                 "." + out.field_names[f];
        const Element value = expect(buf, pos, kMatrix, "struct field", name);
        out.children.push_back(matrix(value.data, name, depth + 1, false));
      }
    }
  }

  // The one miMATRIX element a compressed element holds, inflated with zlib; its adler-32
  // check is verified, and the inflated size must equal the size its tag declares.
  std::string inflate(std::string_view compressed, std::size_t& budget) const {
    z_stream zs{};
    if (inflateInit(&zs) != Z_OK) fail("", "zlib cannot start");
    struct End {
      z_stream* zs;
      ~End() { inflateEnd(zs); }
    } end{&zs};
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data()));
    zs.avail_in = static_cast<uInt>(compressed.size());
    std::string out(8, '\0');
    int rc = run(zs, out, 0);
    if (zs.total_out < 8)
      fail("", "compressed data ends inside its first tag" + zlib_detail(rc, zs));
    const auto type = load_as<std::uint32_t>(out.data(), swap_);
    const auto size = load_as<std::uint32_t>(out.data() + 4, swap_);
    if (type != kMatrix) {
      fail("", "compressed data holds data type " + std::to_string(type) + " (expected miMATRIX)");
    }
    const std::size_t total = 8 + std::size_t{size};
    if (total > budget) {
      fail("", "compressed data declares " + std::to_string(total) +
                   " inflated bytes, beyond what is left of the limit of " +
                   std::to_string(kMaxMatInflatedBytes) + " per file (" + std::to_string(budget) +
                   ")");
    }
    // The buffer grows with what really inflates (a tag may lie), up to one byte more than the
    // tag declares, so that an overlong stream shows itself.
    while (rc == Z_OK && out.size() < total + 1) {
      const std::size_t used = out.size();
      out.resize(std::min(total + 1, std::max<std::size_t>(2 * used, std::size_t{1} << 16)));
      rc = run(zs, out, used);
    }
    if (zs.total_out > total) {
      fail("", "compressed data inflates to more than the " + std::to_string(total) +
                   " bytes its tag declares");
    }
    if (rc != Z_STREAM_END) fail("", "compressed data damaged or cut" + zlib_detail(rc, zs));
    if (zs.total_out != total) {
      fail("", "compressed data inflates to " + std::to_string(zs.total_out) +
                   " bytes, its tag declares " + std::to_string(total));
    }
    if (zs.avail_in != 0) {
      fail("", std::to_string(zs.avail_in) + " byte(s) follow the end of the compressed stream");
    }
    out.resize(total);
    budget -= total;
    return out;
  }

  static int run(z_stream& zs, std::string& out, std::size_t from) {
    zs.next_out = reinterpret_cast<Bytef*>(out.data() + from);
    zs.avail_out = static_cast<uInt>(out.size() - from);
    int rc = Z_OK;
    while (rc == Z_OK && zs.avail_out > 0) rc = ::inflate(&zs, Z_NO_FLUSH);
    return rc;
  }

  static std::string zlib_detail(int rc, const z_stream& zs) {
    if (zs.msg != nullptr) return std::string(" (zlib: ") + zs.msg + ")";
    if (rc == Z_BUF_ERROR || rc == Z_OK) return " (the compressed stream ends early)";
    return " (zlib error " + std::to_string(rc) + ")";
  }

  static std::string shape(const std::vector<std::uint64_t>& dims) {
    std::string s;
    for (const std::uint64_t d : dims) s += (s.empty() ? "" : " x ") + std::to_string(d);
    return s;
  }

  void set_where(std::string where) { where_ = std::move(where); }

 private:
  const std::string& path_;
  bool swap_;
  long arrays_ = 0;
  std::string where_;  ///< appended to messages: which compressed element
};

}  // namespace

std::string class_name(ArrayClass c) {
  static const char* const names[] = {
      "empty",  "cell",   "struct",          "object", "char",   "sparse", "double",
      "single", "int8",   "uint8",           "int16",  "uint16", "int32",  "uint32",
      "int64",  "uint64", "function handle", "opaque"};
  const auto code = static_cast<unsigned>(c);
  if (code < sizeof names / sizeof names[0]) return names[code];
  return "class " + std::to_string(code);
}

std::uint64_t Array::count() const {
  if (array_class == ArrayClass::kEmpty) return 0;
  std::uint64_t n = 1;
  for (const std::uint64_t d : dims) n *= d;  // overflow excluded by the parser
  return n;
}

const Array* Array::field(std::uint64_t index, std::string_view key) const {
  if (array_class != ArrayClass::kStruct || field_names.empty()) return nullptr;
  for (std::size_t f = 0; f < field_names.size(); ++f) {
    if (field_names[f] == key) {
      const std::uint64_t at = index * field_names.size() + f;
      return at < children.size() ? &children[static_cast<std::size_t>(at)] : nullptr;
    }
  }
  return nullptr;
}

std::vector<double> Array::real() const {
  const std::size_t size = type_size(data_type);
  std::vector<double> out;
  if (size == 0) return out;
  out.reserve(data.size() / size);
  for (std::size_t i = 0; i + size <= data.size(); i += size) {
    const char* p = data.data() + i;
    switch (data_type) {
      case kInt8:
        out.push_back(load_as<std::int8_t>(p, swap_bytes));
        break;
      case kUint8:
        out.push_back(load_as<std::uint8_t>(p, swap_bytes));
        break;
      case kInt16:
        out.push_back(load_as<std::int16_t>(p, swap_bytes));
        break;
      case kUint16:
        out.push_back(load_as<std::uint16_t>(p, swap_bytes));
        break;
      case kInt32:
        out.push_back(load_as<std::int32_t>(p, swap_bytes));
        break;
      case kUint32:
        out.push_back(load_as<std::uint32_t>(p, swap_bytes));
        break;
      case kSingle:
        out.push_back(static_cast<double>(load_as<float>(p, swap_bytes)));
        break;
      case kDouble:
        out.push_back(load_as<double>(p, swap_bytes));
        break;
      case kInt64:
        out.push_back(static_cast<double>(load_as<std::int64_t>(p, swap_bytes)));
        break;
      default:
        out.push_back(static_cast<double>(load_as<std::uint64_t>(p, swap_bytes)));
    }
  }
  return out;
}

const Array* File::find(std::string_view name) const {
  for (const Array& v : variables) {
    if (v.name == name) return &v;
  }
  return nullptr;
}

File parse(std::string_view bytes, const std::string& path) {
  auto refuse = [&](const std::string& problem) { throw model::InputError(path, 0, "", problem); };
  if (bytes.size() < 128) {
    refuse("not a MATLAB MAT file: " + std::to_string(bytes.size()) +
           " bytes, shorter than the 128-byte MAT header");
  }
  bool little = false;
  if (bytes[126] == 'I' && bytes[127] == 'M') {
    little = true;
  } else if (!(bytes[126] == 'M' && bytes[127] == 'I')) {
    refuse("not a MATLAB MAT file: no Level 5 endian indicator at bytes 126-127 (found " +
           model::printable(bytes.substr(126, 2)) + ")");
  }
  const bool swap = little != host_is_little_endian();
  const auto version = load_as<std::uint16_t>(bytes.data() + 124, swap);
  if (version == 0x0200) {
    refuse("a MAT 7.3 (HDF5) file: not supported; save it in MATLAB with -v7");
  }
  if (version != 0x0100) {
    refuse("not a MATLAB MAT file: unknown Level 5 version " + std::to_string(version));
  }
  File file;
  Parser parser(path, swap);
  std::size_t budget = kMaxMatInflatedBytes;
  std::size_t pos = 128;
  while (pos < bytes.size()) {
    parser.set_where("");
    const Element e = parser.next(bytes, pos, "");
    if (e.type == kCompressed) {
      parser.set_where(" (in the compressed element at byte " + std::to_string(e.offset) + ")");
      file.inflated.push_back(std::make_unique<std::string>(parser.inflate(e.data, budget)));
      const std::string_view inner(*file.inflated.back());
      file.variables.push_back(parser.matrix(inner.substr(8), "", 1, true));
    } else if (e.type == kMatrix) {
      file.variables.push_back(parser.matrix(e.data, "", 1, true));
    } else {
      refuse("the data element at byte " + std::to_string(e.offset) + " has data type " +
             std::to_string(e.type) + " (a variable is miMATRIX or miCOMPRESSED)");
    }
  }
  return file;
}

}  // namespace bmds::trainer::mat5
