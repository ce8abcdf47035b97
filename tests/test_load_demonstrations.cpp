// Loading demonstrations: LASA .mat and CSV files, the set checks, every error path, and the
// bundled example generator with its CSV writer.
#include <matio.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "bmds/model/input_error.hpp"
#include "bmds/trainer/example_demonstrations.hpp"
#include "bmds/trainer/load_demonstrations.hpp"
#include "support/lasa.hpp"

namespace fs = std::filesystem;
using bmds::model::InputError;
using bmds::trainer::Demonstration;
using bmds::trainer::Demonstrations;
using bmds::trainer::LoadOptions;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// A fresh directory per test case, removed at the end.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    path_ = fs::temp_directory_path() /
            ("bmds_test_loaders_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string file(const std::string& name) const { return (path_ / name).string(); }

  std::string write(const std::string& name, const std::string& content) const {
    const std::string path = file(name);
    std::ofstream out(path, std::ios::binary);
    out << content;
    REQUIRE(out.good());
    return path;
  }

 private:
  fs::path path_;
};

// Runs `load` and requires an InputError naming this file, line and field, whose message
// names them too and contains `words`.
template <typename Load>
void require_input_error(Load&& load, const std::string& file, int line, const std::string& field,
                         const std::string& words) {
  try {
    load();
    FAIL("expected an InputError about " << file << ":" << line << " '" << field << "': " << words);
  } catch (const InputError& e) {
    const std::string message = e.what();
    INFO("message: " << message);
    CHECK(e.file() == file);
    CHECK(e.line() == line);
    CHECK(e.field() == field);
    CHECK(message.rfind(file, 0) == 0);
    if (line > 0) CHECK(message.find(file + ":" + std::to_string(line) + ":") == 0);
    if (!field.empty()) CHECK(message.find("'" + field + "'") != std::string::npos);
    CHECK(message.find(words) != std::string::npos);
  }
}

Demonstrations csv(const std::string& path, std::optional<double> dt = std::nullopt) {
  LoadOptions options;
  options.dt = dt;
  return bmds::trainer::load_csv(path, options);
}

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(),
                                       static_cast<std::size_t>(a.size()) * sizeof(double)) == 0);
}

// ---- writing .mat files with libmatio ----------------------------------------------------

using Fields = std::vector<std::pair<std::string, matvar_t*>>;

matvar_t* mat_double(const Eigen::MatrixXd& m, const char* name = nullptr) {
  std::size_t dims[2] = {static_cast<std::size_t>(m.rows()), static_cast<std::size_t>(m.cols())};
  Eigen::MatrixXd copy = m;  // matio copies the data, but takes a non-const pointer
  return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                       copy.size() > 0 ? copy.data() : nullptr, 0);
}

matvar_t* mat_scalar(double x, const char* name = nullptr) {
  return mat_double(Eigen::MatrixXd::Constant(1, 1, x), name);
}

matvar_t* mat_complex(const Eigen::MatrixXd& re) {
  std::size_t dims[2] = {static_cast<std::size_t>(re.rows()), static_cast<std::size_t>(re.cols())};
  Eigen::MatrixXd real = re, imag = Eigen::MatrixXd::Ones(re.rows(), re.cols());
  mat_complex_split_t split{real.data(), imag.data()};
  return Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &split, MAT_F_COMPLEX);
}

matvar_t* mat_int32(const Eigen::MatrixXd& m) {
  std::size_t dims[2] = {static_cast<std::size_t>(m.rows()), static_cast<std::size_t>(m.cols())};
  std::vector<std::int32_t> data;
  for (Eigen::Index i = 0; i < m.size(); ++i)
    data.push_back(static_cast<std::int32_t>(m.data()[i]));
  return Mat_VarCreate(nullptr, MAT_C_INT32, MAT_T_INT32, 2, dims, data.data(), 0);
}

// A 1 x elements.size() struct array; every element has the same field names.
matvar_t* mat_struct_array(const std::vector<Fields>& elements, const char* name = nullptr) {
  REQUIRE(!elements.empty());
  std::vector<const char*> names;
  for (const auto& field : elements.front()) names.push_back(field.first.c_str());
  names.push_back(nullptr);  // the list of field names ends with a null pointer
  std::size_t dims[2] = {1, elements.size()};
  matvar_t* s = Mat_VarCreateStruct2(name, 2, dims, names.data());
  REQUIRE(s != nullptr);
  for (std::size_t i = 0; i < elements.size(); ++i) {
    for (const auto& field : elements[i]) {
      REQUIRE(Mat_VarSetStructFieldByName(s, field.first.c_str(), i, field.second) == nullptr);
    }
  }
  return s;
}

matvar_t* mat_struct(const Fields& fields) {
  return mat_struct_array({fields});
}

matvar_t* mat_cell(std::vector<matvar_t*> elements, const char* name = "demos") {
  std::size_t dims[2] = {1, elements.size()};
  return Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, elements.data(), 0);
}

std::string write_mat(const TempDir& dir, const std::string& name, std::vector<matvar_t*> vars) {
  const std::string path = dir.file(name);
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  REQUIRE(mat != nullptr);
  for (matvar_t* var : vars) {
    REQUIRE(var != nullptr);
    CHECK(Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE) == 0);
    Mat_VarFree(var);
  }
  Mat_Close(mat);
  return path;
}

// A d x S demo ending at the origin, LASA-like: vel = forward difference, vel(:, S) = 0.
Eigen::MatrixXd demo_pos(int d, int samples, double scale = 10.0) {
  Eigen::MatrixXd pos(d, samples);
  for (int s = 0; s < samples; ++s) {
    for (int k = 0; k < d; ++k) {
      pos(k, s) = scale * (k + 1.0) * (samples - 1.0 - s) / (samples - 1.0) +
                  0.1 * k * s * (samples - 1.0 - s);
    }
  }
  return pos;
}

Eigen::MatrixXd forward_difference(const Eigen::MatrixXd& pos, double dt) {
  Eigen::MatrixXd vel = Eigen::MatrixXd::Zero(pos.rows(), pos.cols());
  for (Eigen::Index s = 0; s + 1 < pos.cols(); ++s) vel.col(s) = (pos.col(s + 1) - pos.col(s)) / dt;
  return vel;
}

Eigen::MatrixXd row_time(int samples, double dt) {
  Eigen::MatrixXd t(1, samples);
  for (int s = 0; s < samples; ++s) t(0, s) = s * dt;
  return t;
}

// The LASA layout: pos, t, vel, acc, dt.
Fields lasa_fields(const Eigen::MatrixXd& pos, double dt) {
  const Eigen::MatrixXd vel = forward_difference(pos, dt);
  return {{"pos", mat_double(pos)},
          {"t", mat_double(row_time(static_cast<int>(pos.cols()), dt))},
          {"vel", mat_double(vel)},
          {"acc", mat_double(forward_difference(vel, dt))},
          {"dt", mat_scalar(dt)}};
}

}  // namespace

// ==== .mat ================================================================================

TEST_CASE("load_mat reads a LASA-layout cell array of structs") {
  TempDir dir;
  const Eigen::MatrixXd a = demo_pos(2, 6), b = demo_pos(2, 7, 12.0);
  const std::string path =
      write_mat(dir, "shape.mat",
                {mat_scalar(0.01, "dt"),
                 mat_cell({mat_struct(lasa_fields(a, 0.01)), mat_struct(lasa_fields(b, 0.02))})});
  const Demonstrations demos = bmds::trainer::load_mat(path);
  REQUIRE(demos.size() == 2);
  CHECK(demos[0].source == path + ": demos{1}");
  CHECK(demos[1].source == path + ": demos{2}");
  CHECK(same_bits(demos[0].pos, a));
  CHECK(same_bits(demos[1].pos, b));
  CHECK(same_bits(demos[1].vel, forward_difference(b, 0.02)));  // kept as is, zero last column
  CHECK(same_bits(demos[1].time, row_time(7, 0.02).transpose()));
}

TEST_CASE("load_mat takes time from t, else the demo's dt, else the file's dt") {
  TempDir dir;
  const Eigen::MatrixXd pos = demo_pos(3, 5);
  const std::string path = write_mat(
      dir, "times.mat",
      {mat_cell(
           {mat_struct({{"pos", mat_double(pos)}, {"t", mat_double(row_time(5, 0.5).transpose())}}),
            mat_struct({{"pos", mat_double(pos)}, {"dt", mat_scalar(0.25)}}),
            mat_struct({{"pos", mat_double(pos)}})}),
       mat_scalar(0.125, "dt")});
  const Demonstrations demos = bmds::trainer::load_mat(path);
  REQUIRE(demos.size() == 3);
  CHECK(demos[0].time[4] == 2.0);  // a column vector t is accepted too
  CHECK(demos[1].time[4] == 1.0);
  CHECK(demos[2].time[4] == 0.5);
  CHECK(demos[2].time[0] == 0.0);
  CHECK(demos[2].vel.size() == 0);  // no vel: left to the trainer (forward differences)
}

TEST_CASE("load_mat accepts a struct array demos") {
  TempDir dir;
  const Eigen::MatrixXd a = demo_pos(2, 4), b = demo_pos(2, 5);
  const std::string path = write_mat(
      dir, "array.mat", {mat_struct_array({lasa_fields(a, 0.1), lasa_fields(b, 0.1)}, "demos")});
  const Demonstrations demos = bmds::trainer::load_mat(path);
  REQUIRE(demos.size() == 2);
  CHECK(demos[1].source == path + ": demos(2)");
  CHECK(same_bits(demos[1].pos, b));
  CHECK(demos[1].time.size() == 5);
}

TEST_CASE("load_mat: unreadable and non-MAT files") {
  TempDir dir;
  const std::string missing = dir.file("missing.mat");
  require_input_error([&] { bmds::trainer::load_mat(missing); }, missing, 0, "", "cannot open");
  const std::string text = dir.write("text.mat", std::string(300, 'x'));
  require_input_error([&] { bmds::trainer::load_mat(text); }, text, 0, "", "not a MATLAB MAT file");
  const std::string tiny = dir.write("tiny.mat", "MATLAB");
  require_input_error([&] { bmds::trainer::load_mat(tiny); }, tiny, 0, "", "not a MATLAB MAT file");
  fs::create_directories(dir.file("folder.mat"));
  require_input_error([&] { bmds::trainer::load_mat(dir.file("folder.mat")); },
                      dir.file("folder.mat"), 0, "", "is a directory");
}

TEST_CASE("load_mat: demos missing or of the wrong kind") {
  TempDir dir;
  const std::string none =
      write_mat(dir, "none.mat", {mat_scalar(0.1, "dt"), mat_scalar(1.0, "other")});
  require_input_error([&] { bmds::trainer::load_mat(none); }, none, 0, "demos", "holds: dt, other");
  const std::string matrix = write_mat(dir, "matrix.mat", {mat_double(demo_pos(2, 5), "demos")});
  require_input_error([&] { bmds::trainer::load_mat(matrix); }, matrix, 0, "demos",
                      "found MATLAB class double");
  const std::string not_struct = write_mat(
      dir, "cell.mat",
      {mat_cell({mat_struct(lasa_fields(demo_pos(2, 5), 0.1)), mat_double(demo_pos(2, 5))})});
  require_input_error([&] { bmds::trainer::load_mat(not_struct); }, not_struct, 0, "demos{2}",
                      "expected a struct");
  const std::string no_pos =
      write_mat(dir, "nopos.mat", {mat_cell({mat_struct({{"dt", mat_scalar(0.1)}})})});
  require_input_error([&] { bmds::trainer::load_mat(no_pos); }, no_pos, 0, "demos{1}.pos",
                      "missing");
}

TEST_CASE("load_mat: wrong shapes, types and sizes") {
  TempDir dir;
  const Eigen::MatrixXd pos = demo_pos(2, 6);
  auto one = [&](const std::string& name, Fields fields) {
    return write_mat(
        dir, name, {mat_cell({mat_struct(lasa_fields(pos, 0.1)), mat_struct(std::move(fields))})});
  };
  const std::string vel =
      one("vel.mat",
          {{"pos", mat_double(pos)}, {"vel", mat_double(demo_pos(2, 5))}, {"dt", mat_scalar(0.1)}});
  require_input_error([&] { bmds::trainer::load_mat(vel); }, vel, 0, "demos{2}.vel",
                      "shape 2x5 differs from pos's 2x6");
  const std::string t =
      one("t.mat", {{"pos", mat_double(pos)}, {"t", mat_double(row_time(5, 0.1))}});
  require_input_error([&] { bmds::trainer::load_mat(t); }, t, 0, "demos{2}.t", "6 time stamps");
  const std::string t_order =
      one("torder.mat", {{"pos", mat_double(pos)}, {"t", mat_double(row_time(6, -0.1))}});
  require_input_error([&] { bmds::trainer::load_mat(t_order); }, t_order, 0, "demos{2}.t",
                      "at sample 2: time not strictly increasing");
  const std::string int_pos = one("int.mat", {{"pos", mat_int32(pos)}, {"dt", mat_scalar(0.1)}});
  require_input_error([&] { bmds::trainer::load_mat(int_pos); }, int_pos, 0, "demos{2}.pos",
                      "class int32");
  const std::string complex_vel =
      one("complex.mat",
          {{"pos", mat_double(pos)}, {"vel", mat_complex(pos)}, {"dt", mat_scalar(0.1)}});
  require_input_error([&] { bmds::trainer::load_mat(complex_vel); }, complex_vel, 0, "demos{2}.vel",
                      "complex");
  const std::string short_demo =
      one("short.mat", {{"pos", mat_double(demo_pos(2, 2))}, {"dt", mat_scalar(0.1)}});
  require_input_error([&] { bmds::trainer::load_mat(short_demo); }, short_demo, 0, "demos{2}.pos",
                      "only 2 sample(s)");
  const std::string wide = write_mat(
      dir, "wide.mat",
      {mat_cell({mat_struct({{"pos", mat_double(demo_pos(13, 5))}, {"dt", mat_scalar(0.1)}})})});
  require_input_error([&] { bmds::trainer::load_mat(wide); }, wide, 0, "demos{1}.pos", "d = 13");
  const std::string no_time = one("notime.mat", {{"pos", mat_double(pos)}});
  require_input_error([&] { bmds::trainer::load_mat(no_time); }, no_time, 0, "demos{2}.t",
                      "no time");
  const std::string bad_dt = one("baddt.mat", {{"pos", mat_double(pos)}, {"dt", mat_scalar(0.0)}});
  require_input_error([&] { bmds::trainer::load_mat(bad_dt); }, bad_dt, 0, "demos{2}.dt",
                      "positive");
  const std::string bad_file_dt = write_mat(
      dir, "badfiledt.mat",
      {mat_double(Eigen::MatrixXd::Ones(1, 2), "dt"),
       mat_cell({mat_struct(lasa_fields(pos, 0.1)), mat_struct({{"pos", mat_double(pos)}})})});
  require_input_error([&] { bmds::trainer::load_mat(bad_file_dt); }, bad_file_dt, 0, "dt",
                      "expected a scalar, found 1x2");
  const std::string unused_file_dt = write_mat(dir, "unuseddt.mat",
                                               {mat_double(Eigen::MatrixXd::Ones(1, 2), "dt"),
                                                mat_cell({mat_struct(lasa_fields(pos, 0.1))})});
  CHECK(bmds::trainer::load_mat(unused_file_dt).size() == 1);  // only checked where it is used
}

TEST_CASE("load_mat: NaN and Inf name the demo and the sample") {
  TempDir dir;
  Eigen::MatrixXd pos = demo_pos(2, 6);
  pos(1, 3) = kNaN;
  const std::string nan =
      write_mat(dir, "nan.mat",
                {mat_cell({mat_struct(lasa_fields(demo_pos(2, 6), 0.1)),
                           mat_struct({{"pos", mat_double(pos)}, {"dt", mat_scalar(0.1)}})})});
  require_input_error([&] { bmds::trainer::load_mat(nan); }, nan, 0, "demos{2}.pos",
                      "NaN at row 2, column (sample) 4");
  Eigen::MatrixXd vel = Eigen::MatrixXd::Zero(2, 6);
  vel(0, 5) = -kInf;
  const std::string inf = write_mat(dir, "inf.mat",
                                    {mat_cell({mat_struct({{"pos", mat_double(demo_pos(2, 6))},
                                                           {"vel", mat_double(vel)},
                                                           {"dt", mat_scalar(0.1)}})})});
  require_input_error([&] { bmds::trainer::load_mat(inf); }, inf, 0, "demos{1}.vel",
                      "Inf at row 1, column (sample) 6");
}

TEST_CASE("load_mat: a truncated file is reported, not half-loaded") {
  TempDir dir;
  const std::string full =
      write_mat(dir, "full.mat",
                {mat_scalar(0.1, "dt"), mat_cell({mat_struct(lasa_fields(demo_pos(2, 50), 0.1)),
                                                  mat_struct(lasa_fields(demo_pos(2, 50), 0.1))})});
  std::string bytes(static_cast<std::size_t>(fs::file_size(full)), '\0');
  std::ifstream in(full, std::ios::binary);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  REQUIRE(in.good());
  REQUIRE(bmds::trainer::load_mat(full).size() == 2);
  // Cuts inside the header, the scalar, every part of the demos and the last byte.
  for (const std::size_t keep :
       {std::size_t{130}, std::size_t{150}, bytes.size() / 4, bytes.size() / 2,
        bytes.size() * 3 / 4, bytes.size() - 8, bytes.size() - 1}) {
    INFO("kept " << keep << " of " << bytes.size() << " bytes");
    const std::string cut = dir.write("cut.mat", bytes.substr(0, keep));
    require_input_error([&] { bmds::trainer::load_mat(cut); }, cut, 0, "", "truncated");
  }
}

TEST_CASE("load_demonstrations reads the LASA dataset as it is") {
  for (const char* shape :
       {"Angle", "CShape", "GShape", "Sine", "JShape", "Leaf_1", "BendedLine", "Multi_Models_1"}) {
    const auto path = bmds::test::lasa_shape_or_skip(shape);
    if (!path) return;
    INFO(*path);
    const Demonstrations demos = bmds::trainer::load_demonstrations({*path}, LoadOptions{});
    REQUIRE(demos.size() == 7);
    for (const Demonstration& demo : demos) {
      CHECK(demo.pos.rows() == 2);
      CHECK(demo.pos.cols() == 1000);
      CHECK(demo.vel.rows() == 2);
      CHECK(demo.vel.cols() == 1000);
      CHECK(demo.time.size() == 1000);
      CHECK(demo.time[0] == 0.0);
      CHECK(demo.pos.col(999).isZero(0.0));  // LASA demos end exactly at the origin
      CHECK(demo.vel.col(999).isZero(0.0));  // and the last velocity is zero padding, kept
      // vel is the forward difference of pos over t (the dataset's README): the three
      // fields were read consistently.
      const double dt = demo.time[1] - demo.time[0];
      CHECK((demo.vel.col(10) - (demo.pos.col(11) - demo.pos.col(10)) / dt).norm() <=
            1e-6 * demo.vel.col(10).norm() + 1e-9);
    }
  }
}

// ==== CSV =================================================================================

TEST_CASE("load_csv reads demo, t and v columns in any order") {
  TempDir dir;
  const std::string path = dir.write("three.csv",
                                     "# three demos in 3-D\n"
                                     "t, x2 ,v1,demo,x1,x3,v2,v3\r\n"
                                     "\n"
                                     "0,2,0.5,b,1,3,0.25,0.125\r\n"
                                     "0.1,1,0.5,b,0.5,1.5,0.25,0.125\n"
                                     "  # a comment between rows\n"
                                     "0.2,0,0,b,0,0,0,0\n"
                                     "1,-4,1e-3,7,+2,6.5,2,3\n"
                                     "2,-2,1E-3,7,1,3.25,2,3\n"
                                     "3,0,0,7,0,0,0,0\n");
  const Demonstrations demos = csv(path);
  REQUIRE(demos.size() == 2);
  CHECK(demos[0].source == path + ": demo 'b' (lines 4-7)");
  CHECK(demos[1].source == path + ": demo '7' (lines 8-10)");
  Eigen::MatrixXd pos_b(3, 3), vel_7(3, 3);
  pos_b << 1, 0.5, 0, 2, 1, 0, 3, 1.5, 0;
  vel_7 << 1e-3, 1e-3, 0, 2, 2, 0, 3, 3, 0;
  CHECK(same_bits(demos[0].pos, pos_b));
  CHECK(same_bits(demos[1].vel, vel_7));
  CHECK(demos[0].time[1] == 0.1);
  CHECK(demos[1].time[2] == 3.0);
  CHECK(demos[1].pos(0, 0) == 2.0);
}

TEST_CASE("load_csv without demo and t columns uses the given dt") {
  TempDir dir;
  const std::string path = dir.write("one.csv", "x1\n3\n2\n1\n0\n");
  const Demonstrations demos = csv(path, 0.5);
  REQUIRE(demos.size() == 1);
  CHECK(demos[0].source == path);
  CHECK(demos[0].pos.rows() == 1);
  CHECK(demos[0].pos.cols() == 4);
  CHECK(demos[0].vel.size() == 0);
  CHECK(demos[0].time[3] == 1.5);
  require_input_error([&] { csv(path); }, path, 1, "t", "no time column");
  require_input_error([&] { csv(path, -1.0); }, path, 0, "dt", "positive");
}

TEST_CASE("load_csv with velocities and no time column") {
  TempDir dir;
  const std::string path = dir.write("v.csv", "v1,x1,x2,v2\n1,2,3,4\n5,6,7,8\n9,10,11,12\n");
  const Demonstrations demos = csv(path, 0.01);
  REQUIRE(demos.size() == 1);
  CHECK(demos[0].vel(1, 2) == 12.0);
  CHECK(demos[0].pos(0, 1) == 6.0);
  CHECK(demos[0].time[2] == 0.02);
}

TEST_CASE("load_csv: file and header errors") {
  TempDir dir;
  const std::string missing = dir.file("missing.csv");
  require_input_error([&] { csv(missing, 1.0); }, missing, 0, "", "cannot open");
  fs::create_directories(dir.file("folder.csv"));
  require_input_error([&] { csv(dir.file("folder.csv"), 1.0); }, dir.file("folder.csv"), 0, "",
                      "is a directory");
  const std::string empty = dir.write("empty.csv", "\n  \n");
  require_input_error([&] { csv(empty, 1.0); }, empty, 0, "", "empty file");
  const std::string comments = dir.write("comments.csv", "# x1,x2\n#\n");
  require_input_error([&] { csv(comments, 1.0); }, comments, 2, "", "missing header");
  const std::string data_first = dir.write("nohead.csv", "# c\n1,2\n3,4\n5,6\n");
  require_input_error([&] { csv(data_first, 1.0); }, data_first, 2, "", "missing header");
  const std::string unknown = dir.write("unknown.csv", "x1,y1\n1,2\n");
  require_input_error([&] { csv(unknown, 1.0); }, unknown, 1, "y1", "unknown column");
  const std::string upper = dir.write("upper.csv", "X1\n1\n");
  require_input_error([&] { csv(upper, 1.0); }, upper, 1, "X1", "unknown column");
  const std::string leading_zero = dir.write("zero.csv", "x01\n1\n");
  require_input_error([&] { csv(leading_zero, 1.0); }, leading_zero, 1, "x01", "unknown column");
  const std::string duplicate = dir.write("dup.csv", "\n# c\nx1,x2,x1\n");
  require_input_error([&] { csv(duplicate, 1.0); }, duplicate, 3, "x1", "duplicate column");
  const std::string no_x1 = dir.write("nox1.csv", "t,demo\n");
  require_input_error([&] { csv(no_x1); }, no_x1, 1, "x1", "missing");
  const std::string gap = dir.write("gap.csv", "x1,x3\n");
  require_input_error([&] { csv(gap, 1.0); }, gap, 1, "x2", "without gaps");
  const std::string starts_at_2 = dir.write("x2.csv", "x2\n");
  require_input_error([&] { csv(starts_at_2, 1.0); }, starts_at_2, 1, "x1", "without gaps");
  const std::string some_v = dir.write("somev.csv", "x1,x2,v1\n");
  require_input_error([&] { csv(some_v, 1.0); }, some_v, 1, "v2", "all of v1..v2 or none");
  const std::string extra_v = dir.write("extrav.csv", "x1,v1,v2\n");
  require_input_error([&] { csv(extra_v, 1.0); }, extra_v, 1, "v2", "without a position column");
  std::string wide = "x1";
  for (int k = 2; k <= 13; ++k) wide += ",x" + std::to_string(k);
  const std::string too_wide = dir.write("wide.csv", wide + "\n");
  require_input_error([&] { csv(too_wide, 1.0); }, too_wide, 1, "x13",
                      "d = 13 is above the maximum 12");
  const std::string no_rows = dir.write("norows.csv", "x1,x2\n# nothing\n");
  require_input_error([&] { csv(no_rows, 1.0); }, no_rows, 1, "", "no data rows");
}

TEST_CASE("load_csv: a 12-column file is accepted") {
  TempDir dir;
  std::string header = "x1", row = "1";
  for (int k = 2; k <= 12; ++k) {
    header += ",x" + std::to_string(k);
    row += "," + std::to_string(k);
  }
  const std::string path =
      dir.write("d12.csv", header + "\n" + row + "\n" + row + "\n" + row + "\n");
  const Demonstrations demos = csv(path, 1.0);
  REQUIRE(demos.size() == 1);
  CHECK(demos[0].pos.rows() == 12);
  CHECK(demos[0].pos(11, 2) == 12.0);
}

TEST_CASE("load_csv: row errors name the line and the column") {
  TempDir dir;
  const std::string head = "# demo file\ndemo,t,x1,x2\n";
  auto file = [&](const std::string& name, const std::string& rows) {
    return dir.write(name, head + rows);
  };
  const std::string fields = file("fields.csv", "a,0,1,2\na,1,1\n");
  require_input_error([&] { csv(fields); }, fields, 4, "", "expected 4 fields");
  const std::string trailing = file("trailing.csv", "a,0,1,2,\n");
  require_input_error([&] { csv(trailing); }, trailing, 3, "", "found 5");
  const std::string word = file("word.csv", "a,0,1,2\na,1,1,abc\n");
  require_input_error([&] { csv(word); }, word, 4, "x2", "not a number: 'abc'");
  const std::string partial = file("partial.csv", "a,0,1.5x,2\n");
  require_input_error([&] { csv(partial); }, partial, 3, "x1", "not a number: '1.5x'");
  const std::string blank = file("blank.csv", "a,0,,2\n");
  require_input_error([&] { csv(blank); }, blank, 3, "x1", "not a number: ''");
  const std::string huge = file("huge.csv", "a,0,1,1e400\n");
  require_input_error([&] { csv(huge); }, huge, 3, "x2", "out of the range of double: '1e400'");
  const std::string nan = file("nan.csv", "a,0,1,2\na,1,1,NaN\n");
  require_input_error([&] { csv(nan); }, nan, 4, "x2", "NaN");
  const std::string inf = file("inf.csv", "a,0,1,2\na,1,-inf,2\n");
  require_input_error([&] { csv(inf); }, inf, 4, "x1", "Inf");
  const std::string t_inf = file("tinf.csv", "a,inf,1,2\n");
  require_input_error([&] { csv(t_inf); }, t_inf, 3, "t", "Inf");
  const std::string t_order = file("torder.csv", "a,0,1,2\na,0.5,1,2\na,0.5,1,2\n");
  require_input_error([&] { csv(t_order); }, t_order, 5, "t", "not strictly increasing");
  const std::string no_name = file("noname.csv", "a,0,1,2\n,1,1,2\n");
  require_input_error([&] { csv(no_name); }, no_name, 4, "demo", "empty demo name");
  const std::string split =
      file("split.csv", "a,0,1,2\na,1,1,2\na,2,1,2\nb,0,1,2\nb,1,1,2\nb,2,1,2\na,3,0,0\n");
  require_input_error([&] { csv(split); }, split, 9, "demo", "demo 'a' are not contiguous");
  const std::string short_demo = file("short.csv", "a,0,1,2\na,1,1,2\na,2,1,2\nb,0,1,2\nb,1,1,2\n");
  require_input_error([&] { csv(short_demo); }, short_demo, 6, "demo",
                      "demo 'b' has only 2 sample(s)");
  const std::string short_single = dir.write("short1.csv", "x1,x2\n1,2\n3,4\n");
  require_input_error([&] { csv(short_single, 1.0); }, short_single, 2, "", "only 2 sample(s)");
}

// ==== the set =============================================================================

TEST_CASE("load_demonstrations dispatches by extension and combines files") {
  TempDir dir;
  const std::string mat =
      write_mat(dir, "a.MAT", {mat_cell({mat_struct(lasa_fields(demo_pos(2, 5), 0.1))})});
  const std::string upper = dir.write("b.CsV", "x1,x2\n10,20\n5,10\n0,0\n");
  LoadOptions options;
  options.dt = 0.1;
  const Demonstrations demos = bmds::trainer::load_demonstrations({mat, upper}, options);
  REQUIRE(demos.size() == 2);
  CHECK(demos[1].source == upper);
  const std::string text = dir.write("c.txt", "x1\n1\n2\n3\n");
  require_input_error(
      [&] {
        bmds::trainer::load_demonstrations({mat, text}, options);
      },
      text, 0, "", "unknown file type '.txt'");
  require_input_error([&] { bmds::trainer::load_demonstrations({}, options); }, "input", 0, "",
                      "no input files");
}

TEST_CASE("load_demonstrations: all demos need the same dimension") {
  TempDir dir;
  const std::string two = dir.write("two.csv", "x1,x2\n1,1\n0.5,0.5\n0,0\n");
  const std::string three =
      dir.write("three.csv", "demo,x1,x2,x3\nfirst,1,1,1\nfirst,0.5,0.5,0.5\nfirst,0,0,0\n");
  LoadOptions options;
  options.dt = 0.1;
  require_input_error(
      [&] {
        bmds::trainer::load_demonstrations({two, three}, options);
      },
      three, 0, "", "demo 'first' (lines 2-4): dimension d = 3, but " + two + " has d = 2");
}

TEST_CASE("load_demonstrations: end points must agree") {
  TempDir dir;
  // Bounding box diagonal: sqrt(10^2 + 10^2) = 14.14; 5% of it is 0.707.
  const std::string path = dir.write("ends.csv",
                                     "demo,x1,x2\n"
                                     "1,10,10\n1,5,5\n1,0,0\n"
                                     "2,10,9\n2,5,4\n2,0.1,0\n"
                                     "3,9,10\n3,4,6\n3,-0.1,2\n");
  LoadOptions options;
  options.dt = 0.1;
  require_input_error([&] { bmds::trainer::load_demonstrations({path}, options); }, path, 0, "",
                      "demo '3' (lines 8-10): ends 1.33708 away from the mean end point");
  options.end_tolerance_rel = 0.1;  // 1.41 allowed
  CHECK(bmds::trainer::load_demonstrations({path}, options).size() == 3);
  options.end_tolerance_rel = -1.0;
  require_input_error([&] { bmds::trainer::load_demonstrations({path}, options); }, "options", 0,
                      "end_tolerance_rel", "must be finite");
}

TEST_CASE("check_demonstrations checks demonstrations built in code") {
  Demonstration demo;
  demo.source = "made in code";
  demo.pos = demo_pos(2, 4);
  demo.time = row_time(4, 0.1).transpose();
  CHECK_NOTHROW(bmds::trainer::check_demonstrations({demo}, LoadOptions{}));
  Demonstration nan = demo;
  nan.pos(0, 1) = kNaN;
  require_input_error(
      [&] {
        bmds::trainer::check_demonstrations({demo, nan}, LoadOptions{});
      },
      "made in code", 0, "", "position at row 1, sample 2: NaN");
  Demonstration backwards = demo;
  backwards.time[2] = backwards.time[1];
  require_input_error([&] { bmds::trainer::check_demonstrations({backwards}, LoadOptions{}); },
                      "made in code", 0, "", "sample 3: time not strictly increasing");
  require_input_error([&] { bmds::trainer::check_demonstrations({}, LoadOptions{}); }, "input", 0,
                      "", "no demonstrations");
}

// ==== the bundled example =================================================================

TEST_CASE("the example generator is deterministic and seed-dependent") {
  const std::uint64_t seed = 20261212;
  INFO("seed " << seed);
  const Demonstrations a = bmds::trainer::make_example_demonstrations(seed);
  const Demonstrations b = bmds::trainer::make_example_demonstrations(seed);
  const Demonstrations c = bmds::trainer::make_example_demonstrations(seed + 1);
  REQUIRE(a.size() == 5);
  REQUIRE(b.size() == 5);
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(same_bits(a[i].pos, b[i].pos));
    CHECK(same_bits(a[i].vel, b[i].vel));
    CHECK(same_bits(a[i].time, b[i].time));
  }
  CHECK_FALSE(same_bits(a[0].pos, c[0].pos));
  CHECK(bmds::trainer::make_example_demonstrations(seed, 2).size() == 2);
  CHECK_THROWS_AS(bmds::trainer::make_example_demonstrations(seed, 0), std::invalid_argument);
}

TEST_CASE("the example looks like human demonstrations of one motion") {
  for (const std::uint64_t seed : {1ULL, 2ULL, 77ULL}) {
    INFO("seed " << seed);
    const Demonstrations demos = bmds::trainer::make_example_demonstrations(seed, 7);
    CHECK_NOTHROW(bmds::trainer::check_demonstrations(demos, LoadOptions{}));
    for (const Demonstration& demo : demos) {
      INFO(demo.source);
      const Eigen::Index s = demo.pos.cols();
      CHECK(demo.pos.rows() == 2);
      CHECK(s >= 400);
      CHECK(s <= 1000);
      CHECK(demo.pos.col(s - 1).isZero(0.0));  // exactly at the origin
      const double dt = demo.time[1] - demo.time[0];
      CHECK(demo.time[s - 1] == Approx(dt * static_cast<double>(s - 1)).epsilon(1e-12));
      const Eigen::RowVectorXd speed = demo.vel.colwise().norm();
      Eigen::Index peak_at = 0;
      const double peak = speed.maxCoeff(&peak_at);
      CHECK(speed[0] == 0.0);              // starts at rest
      CHECK(speed[s - 1] > 0.005 * peak);  // ends slowly, not at rest
      CHECK(speed[s - 1] < 0.1 * peak);
      CHECK(peak_at > s / 4);  // bell-shaped: the peak is in the middle
      CHECK(peak_at < 3 * s / 4);
      const Eigen::MatrixXd steps = demo.pos.rightCols(s - 1) - demo.pos.leftCols(s - 1);
      const double length = steps.colwise().norm().sum();
      CHECK(length > 30.0);
      CHECK(length < 50.0);
      // Velocity is the time derivative of position: the forward difference matches the
      // trapezoid of the velocities to second order in dt.
      const Eigen::MatrixXd mean_vel = 0.5 * (demo.vel.rightCols(s - 1) + demo.vel.leftCols(s - 1));
      CHECK((steps / dt - mean_vel).cwiseAbs().maxCoeff() < 1e-3 * peak);
      // Nearby starts around (-30, 0).
      CHECK((demo.pos.col(0) - Eigen::Vector2d(-30.0, 0.0)).norm() < 10.0);
    }
  }
}

TEST_CASE("the example written as CSV reads back bit for bit") {
  TempDir dir;
  const std::uint64_t seed = 99;
  INFO("seed " << seed);
  const Demonstrations demos = bmds::trainer::make_example_demonstrations(seed, 3);
  const std::string path = dir.file("example.csv");
  bmds::trainer::write_demonstrations_csv(demos, path);
  const Demonstrations back = bmds::trainer::load_demonstrations({path}, LoadOptions{});
  REQUIRE(back.size() == demos.size());
  for (std::size_t i = 0; i < demos.size(); ++i) {
    CHECK(same_bits(back[i].pos, demos[i].pos));
    CHECK(same_bits(back[i].vel, demos[i].vel));
    CHECK(same_bits(back[i].time, demos[i].time));
  }
  // Without velocities the v columns are left out.
  Demonstrations no_vel = demos;
  no_vel[1].vel.resize(0, 0);
  bmds::trainer::write_demonstrations_csv(no_vel, path);
  const Demonstrations back2 = csv(path);
  CHECK(back2[0].vel.size() == 0);
  CHECK(same_bits(back2[2].pos, demos[2].pos));
  // A failed write leaves nothing behind.
  const std::string nowhere = dir.file("no/such/dir/example.csv");
  CHECK_THROWS(bmds::trainer::write_demonstrations_csv(demos, nowhere));
  CHECK_FALSE(fs::exists(nowhere));
}
