// The .mat reader against damaged and edited files: declared sizes that the bytes cannot hold
// are refused before anything is allocated, compressed data must pass zlib's checks, and a
// file either loads exactly what was written or is refused. Files are built from synthetic data
// (tests/support/mat5_writer.hpp, and libmatio's writer as an independent one).
#include <matio.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bmds/model/input_error.hpp"
#include "bmds/trainer/input_limits.hpp"
#include "bmds/trainer/load_demonstrations.hpp"
#include "support/mat5_writer.hpp"

namespace fs = std::filesystem;
using bmds::model::InputError;
using bmds::test::mat5::Writer;
using bmds::trainer::Demonstrations;
using bmds::trainer::parse_mat;

namespace {

// d x S positions of a demo ending at the origin, column-major.
std::vector<double> positions(int d, int samples) {
  std::vector<double> out;
  for (int s = 0; s < samples; ++s) {
    for (int k = 0; k < d; ++k) out.push_back((k + 1.0) * (samples - 1.0 - s) - 0.01 * k * s);
  }
  return out;
}

std::vector<double> times(int samples, double dt) {
  std::vector<double> out;
  for (int s = 0; s < samples; ++s) out.push_back(s * dt);
  return out;
}

// One LASA-like demo: struct {pos, t}; pos_dims may disagree with the 2 x 50 data.
std::string demo(const Writer& w, std::vector<std::int32_t> pos_dims = {2, 50}) {
  return w.structure({1, 1}, {"pos", "t"},
                     {w.doubles(pos_dims, positions(2, 50)), w.doubles({1, 50}, times(50, 0.01))});
}

// A file with `demos` (the given cell array element) and a file-level dt, compressed or not.
std::string file(const Writer& w, const std::string& demos, bool compress) {
  const std::string dt = w.doubles({1, 1}, {0.01}, "dt");
  return w.header() + (compress ? w.compressed(dt) + w.compressed(demos) : dt + demos);
}

// The refusal of `bytes`: an InputError naming "x.mat" and the field, with `words`.
void require_refusal(const std::string& bytes, const std::string& field, const std::string& words) {
  try {
    parse_mat(bytes, "x.mat");
    FAIL("expected a refusal naming '" << field << "': " << words);
  } catch (const InputError& e) {
    INFO("message: " << e.what());
    CHECK(e.file() == "x.mat");
    CHECK(e.field() == field);
    CHECK(std::string(e.what()).find(words) != std::string::npos);
  }
}

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}

bool same_demos(const Demonstrations& a, const Demonstrations& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!same_bits(a[i].pos, b[i].pos) || !same_bits(a[i].vel, b[i].vel) ||
        !same_bits(a[i].time, b[i].time)) {
      return false;
    }
  }
  return true;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A compressed LASA-layout file written by libmatio: 3 demos {pos, t, vel}, and dt.
std::string libmatio_compressed_file(const fs::path& path) {
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  REQUIRE(mat != nullptr);
  std::vector<matvar_t*> cells;
  for (int k = 0; k < 3; ++k) {
    std::vector<double> pos = positions(2, 40 + k), t = times(40 + k, 0.02);
    for (double& p : pos) p *= 1.0 + 0.1 * k;
    std::size_t pos_dims[2] = {2, pos.size() / 2}, t_dims[2] = {1, t.size()}, one[2] = {1, 1};
    const char* names[] = {"pos", "t", "vel", nullptr};
    matvar_t* s = Mat_VarCreateStruct2(nullptr, 2, one, names);
    Mat_VarSetStructFieldByName(
        s, "pos", 0,
        Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, pos_dims, pos.data(), 0));
    Mat_VarSetStructFieldByName(
        s, "t", 0, Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, t_dims, t.data(), 0));
    Mat_VarSetStructFieldByName(
        s, "vel", 0,
        Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, pos_dims, pos.data(), 0));
    cells.push_back(s);
  }
  std::size_t dims[2] = {1, cells.size()};
  matvar_t* demos = Mat_VarCreate("demos", MAT_C_CELL, MAT_T_CELL, 2, dims, cells.data(), 0);
  REQUIRE(Mat_VarWrite(mat, demos, MAT_COMPRESSION_ZLIB) == 0);
  Mat_VarFree(demos);
  Mat_Close(mat);
  return read_bytes(path.string());
}

fs::path temp_path(const std::string& name) {
  return fs::temp_directory_path() / ("bmds_hostile_mat_" + std::to_string(::getpid()) + name);
}

}  // namespace

TEST_CASE("the MAT 5 reader: both byte orders, compressed or not, the same bits") {
  for (const bool big : {false, true}) {
    for (const bool compress : {false, true}) {
      INFO("big-endian " << big << ", compressed " << compress);
      const Writer w(big);
      const Demonstrations demos =
          parse_mat(file(w, w.cell({1, 2}, {demo(w), demo(w)}, "demos"), compress), "x.mat");
      REQUIRE(demos.size() == 2);
      CHECK(demos[1].source == "x.mat: demos{2}");
      const std::vector<double> pos = positions(2, 50);
      CHECK(same_bits(demos[1].pos, Eigen::Map<const Eigen::MatrixXd>(pos.data(), 2, 50)));
      CHECK(demos[0].time[49] == 49 * 0.01);
    }
  }
}

TEST_CASE("edited dimensions that the data cannot hold are refused, naming the array") {
  const Writer w;
  for (const bool compress : {false, true}) {
    INFO("compressed " << compress);
    // demos made 1 x 10^8 with one demo's bytes behind it.
    require_refusal(file(w, w.cell({1, 100000000}, {demo(w)}, "demos"), compress), "demos",
                    "declares 1 x 100000000 = 100000000 cells");
    // pos made 2 x 2^30 over the bytes of 2 x 50 doubles.
    require_refusal(file(w, w.cell({1, 1}, {demo(w, {2, 1 << 30})}, "demos"), compress),
                    "demos{1}.pos", "declares 2 x 1073741824 = 2147483648 values of 8 byte(s)");
    // a struct of 10^8 elements, and dimensions whose product overflows 64 bits.
    require_refusal(
        file(w,
             w.cell({1, 1}, {w.structure({10000, 10000}, {"pos"}, {w.doubles({2, 1}, {1, 2})})},
                    "demos"),
             compress),
        "demos{1}", "declares 10000 x 10000 = 100000000 structs");
    require_refusal(
        file(w,
             w.cell({1, 1}, {demo(w, {2147483647, 2147483647, 2147483647, 2147483647})}, "demos"),
             compress),
        "demos{1}.pos", "overflow");
  }
  // A smaller pos than its data: also a disagreement, not a silent cut.
  require_refusal(file(w, w.cell({1, 1}, {demo(w, {2, 49})}, "demos"), false), "demos{1}.pos",
                  "holds 800 bytes");
}

TEST_CASE("compressed data must pass zlib's checks and inflate to what its tag declares") {
  const Writer w;
  const std::string good = file(w, w.cell({1, 1}, {demo(w)}, "demos"), true);
  REQUIRE(parse_mat(good, "x.mat").size() == 1);
  // The adler-32 check value at the end of the last compressed stream.
  std::string bad_check = good;
  bad_check[bad_check.size() - 2] = static_cast<char>(bad_check[bad_check.size() - 2] ^ 0x40);
  require_refusal(bad_check, "", "incorrect data check");
  // A stream cut short (the element's size shrunk to match, so the file itself is whole).
  const std::string inner = w.cell({1, 1}, {demo(w)}, "demos");
  std::string cut = w.compressed(inner);
  cut.resize(cut.size() - 10);
  const std::uint32_t size = static_cast<std::uint32_t>(cut.size() - 8);
  std::memcpy(&cut[4], &size, 4);
  require_refusal(w.header() + cut, "", "compressed data damaged or cut");
  // A tag that declares more than the inflated stream holds.
  std::string longer = inner;
  const std::uint32_t declared = static_cast<std::uint32_t>(inner.size() - 8 + 64);
  std::memcpy(&longer[4], &declared, 4);
  require_refusal(w.header() + w.compressed(longer), "", "inflates to");
  // A zip bomb: a tag that declares 2^32 - 1 bytes is refused before inflating.
  std::string bomb = inner;
  const std::uint32_t huge = 0xffffffffu;
  std::memcpy(&bomb[4], &huge, 4);
  require_refusal(w.header() + w.compressed(bomb), "", "beyond what is left of the limit");
}

TEST_CASE("a damaged compressed file either loads exactly what was written or is refused") {
  // Every byte of the compressed data flipped in turn (the MAT header and the element tags
  // included): zlib's adler-32 detects every single-byte change of the inflated data.
  const fs::path path = temp_path("_flips.mat");
  const std::string clean_bytes = libmatio_compressed_file(path);
  fs::remove(path);
  const Demonstrations clean = parse_mat(clean_bytes, "clean.mat");
  REQUIRE(clean.size() == 3);
  int refused = 0, identical = 0;
  const std::size_t step = std::max<std::size_t>(1, clean_bytes.size() / 600);
  for (std::size_t at = 0; at < clean_bytes.size(); at += step) {
    for (const int mask : {0x01, 0x80, 0xff}) {
      std::string bytes = clean_bytes;
      bytes[at] = static_cast<char>(static_cast<unsigned char>(bytes[at]) ^ mask);
      INFO("byte " << at << " of " << bytes.size() << " xor " << mask);
      try {
        const Demonstrations got = parse_mat(bytes, "flipped.mat");
        REQUIRE(same_demos(got, clean));  // the header's free text, padding: nothing read
        ++identical;
      } catch (const InputError& e) {
        CHECK(e.file() == "flipped.mat");
        ++refused;
      }
    }
  }
  INFO(refused << " refused, " << identical << " identical");
  CHECK(refused > 3 * identical);  // most bytes are compressed data: their flips must be caught
}

TEST_CASE("limits: nesting depth, arrays per file, demos per file, unsupported versions") {
  const Writer w;
  std::string nested = demo(w);
  std::string deepest = "demos";  // the first array beyond the depth limit
  for (int i = 0; i < bmds::trainer::kMaxMatDepth + 1; ++i) nested = w.cell({1, 1}, {nested});
  for (int i = 0; i < bmds::trainer::kMaxMatDepth; ++i) deepest += "{1}";
  require_refusal(w.header() + w.cell({1, 1}, {nested}, "demos"), deepest, "nested deeper than");
  std::vector<std::string> many(bmds::trainer::kMaxDemos + 1, w.doubles({0, 0}, {}));
  require_refusal(w.header() + w.cell({1, static_cast<std::int32_t>(many.size())}, many, "demos"),
                  "demos", "above the limit of 1000");
  std::string v73 = w.header();
  v73[124] = 0;
  v73[125] = 2;
  require_refusal(v73, "", "MAT 7.3 (HDF5)");
  require_refusal(std::string(200, '\0'), "", "not a MATLAB MAT file");
}

TEST_CASE("every LASA file reads to the same bits as libmatio reads it") {
  const char* root = std::getenv("BMDS_LASA_DIR");
  if (root == nullptr || *root == '\0') root = std::getenv("BMDS_LASA_DIR_DEFAULT");
  const fs::path dir = fs::path(root == nullptr ? "" : root) / "mat";
  if (!fs::is_directory(dir)) {
    WARN("LASA dataset not found at '" << dir.string() << "'; skipping");
    return;
  }
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".mat") continue;
    INFO(entry.path().string());
    ++files;
    const Demonstrations ours = bmds::trainer::load_mat(entry.path().string());
    mat_t* mat = Mat_Open(entry.path().c_str(), MAT_ACC_RDONLY);
    REQUIRE(mat != nullptr);
    matvar_t* demos = Mat_VarRead(mat, "demos");
    REQUIRE(demos != nullptr);
    REQUIRE(demos->class_type == MAT_C_CELL);
    REQUIRE(ours.size() == demos->dims[1]);
    for (std::size_t k = 0; k < ours.size(); ++k) {
      matvar_t* cell = Mat_VarGetCell(demos, static_cast<int>(k));
      for (const char* key : {"pos", "vel", "t"}) {
        const matvar_t* field = Mat_VarGetStructFieldByName(cell, key, 0);
        REQUIRE(field != nullptr);
        const Eigen::MatrixXd& mine = std::string(key) == "pos"   ? ours[k].pos
                                      : std::string(key) == "vel" ? ours[k].vel
                                                                  : Eigen::MatrixXd(ours[k].time);
        REQUIRE(static_cast<std::size_t>(mine.size()) == field->nbytes / sizeof(double));
        CHECK(std::memcmp(mine.data(), field->data, field->nbytes) == 0);
      }
    }
    Mat_VarFree(demos);
    Mat_Close(mat);
  }
  CHECK(files >= 20);
}
