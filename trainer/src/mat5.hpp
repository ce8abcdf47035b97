// The subset of MATLAB's Level 5 MAT-file format that demonstrations need, parsed from memory
// with every size checked against the bytes that hold it before anything is allocated
// (docs/input-formats.md, "Limits"). Format: MathWorks, "MAT-File Format", Level 5.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace bmds::trainer::mat5 {

/// MATLAB array classes (the mxCLASS codes of the format).
enum class ArrayClass : std::uint8_t {
  kEmpty = 0,  ///< an array element of 0 bytes (MATLAB writes [] in a cell this way)
  kCell = 1,
  kStruct = 2,
  kObject = 3,
  kChar = 4,
  kSparse = 5,
  kDouble = 6,
  kSingle = 7,
  kInt8 = 8,
  kUint8 = 9,
  kInt16 = 10,
  kUint16 = 11,
  kInt32 = 12,
  kUint32 = 13,
  kInt64 = 14,
  kUint64 = 15,
  kFunction = 16,
  kOpaque = 17,
};

/// "double", "cell", ... for messages; "class 42" for a code outside the format.
std::string class_name(ArrayClass c);

/// One array. Numeric data stays in the file's bytes until real() converts it.
struct Array {
  std::string name;  ///< top-level variables only
  ArrayClass array_class = ArrayClass::kEmpty;
  bool is_complex = false;
  bool is_logical = false;
  std::vector<std::uint64_t> dims;       ///< rank >= 2 (empty for kEmpty)
  std::vector<std::string> field_names;  ///< kStruct
  /// kCell: one per element (column-major); kStruct: element-major, then field order.
  std::vector<Array> children;
  std::uint32_t data_type = 0;  ///< numeric classes: storage type of the real part (miDOUBLE...)
  std::string_view data;        ///< numeric classes: the real part's bytes
  bool swap_bytes = false;      ///< the file's byte order differs from this machine's

  std::uint64_t count() const;  ///< product of dims (0 for kEmpty); dims were checked
  /// Struct field `key` of element `index`, or nullptr.
  const Array* field(std::uint64_t index, std::string_view key) const;
  /// The real part as doubles, column-major. Numeric classes only.
  std::vector<double> real() const;
};

/// A parsed file: its top-level variables. Owns the inflated bytes the arrays point into.
struct File {
  std::vector<Array> variables;
  std::vector<std::unique_ptr<std::string>> inflated;
  const Array* find(std::string_view name) const;
};

/// Parses `bytes` (a whole file). Throws InputError(path, 0, "", ...) naming the byte offset
/// of the first problem: not a MAT 5 file, a size that does not fit, compressed data that
/// fails zlib's checks, a limit exceeded (docs/input-formats.md).
File parse(std::string_view bytes, const std::string& path);

}  // namespace bmds::trainer::mat5
