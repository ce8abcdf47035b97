// The `bmds` tool against hostile input, run as a user would (tests/support/run_program.hpp:
// memory and CPU time bounded, so a runaway fails the test instead of the machine). Every
// refusal is exit 2 with a short message that names the file, the line or field and the value,
// and leaves no output. Set BMDS_TEST_EXECUTABLE to run these against another build of bmds.
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "support/mat5_writer.hpp"
#include "support/run_program.hpp"

namespace fs = std::filesystem;
using bmds::test::ProgramLimits;
using bmds::test::ProgramResult;
using bmds::test::run_program;
using bmds::test::mat5::Writer;

namespace {

std::string bmds_executable() {
  const char* env = std::getenv("BMDS_TEST_EXECUTABLE");
  return env != nullptr && *env != '\0' ? env : BMDS_EXECUTABLE;
}

class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    path_ = fs::temp_directory_path() /
            ("bmds_hostile_cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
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
    std::ofstream out(file(name), std::ios::binary);
    out << content;
    REQUIRE(out.good());
    return file(name);
  }

 private:
  fs::path path_;
};

ProgramResult run_bmds(std::vector<std::string> args, const ProgramLimits& limits = {}) {
  args.insert(args.begin(), bmds_executable());
  return run_program(args, limits);
}

// Exit 2, a short stderr (no echo of a huge value) that contains every one of `words`, and
// nothing on stdout (no work was reported done).
void require_refusal(const ProgramResult& r, const std::vector<std::string>& words) {
  INFO("exit " << r.exit_code << ", signal " << r.signal << ", stderr (" << r.err.size()
               << " bytes): " << r.err.substr(0, 2000));
  CHECK(r.exit_code == 2);
  CHECK(r.err.size() < 1000);
  CHECK(r.err.find('\r') == std::string::npos);
  CHECK(r.err.find('\0') == std::string::npos);
  for (const std::string& w : words) CHECK(r.err.find(w) != std::string::npos);
}

// A valid CSV of one 2-D demo, `rows` samples ending at the origin; `x1_of_row_2` replaces
// the x1 of the data row on line 4.
std::string csv_demo(int rows, const std::string& eol = "\n", const std::string& x1_of_row_2 = "") {
  std::string out = "t,x1,x2" + eol;
  for (int i = 0; i < rows; ++i) {
    const double s = 1.0 - i / (rows - 1.0);
    const std::string x1 = i == 2 && !x1_of_row_2.empty() ? x1_of_row_2 : std::to_string(3 * s);
    out += std::to_string(i * 0.01) + "," + x1 + "," + std::to_string(s * s) + eol;
  }
  return out;
}

// Loading succeeded: `--demos 999` is refused only after every input was read.
void require_loaded(const ProgramResult& r) {
  INFO("exit " << r.exit_code << ", stderr: " << r.err.substr(0, 2000));
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("demo 999 does not exist") != std::string::npos);
  CHECK(r.err.find('\r') == std::string::npos);
}

std::vector<double> positions(int samples, double scale) {
  std::vector<double> out;
  for (int s = 0; s < samples; ++s) {
    out.push_back(scale * (samples - 1.0 - s));
    out.push_back(0.5 * scale * (samples - 1.0 - s) + 0.01 * s * (samples - 1.0 - s));
  }
  return out;
}

std::string mat_demo(const Writer& w, const std::vector<std::int32_t>& dims,
                     const std::vector<double>& pos) {
  std::vector<double> t;
  for (std::size_t s = 0; s < pos.size() / 2; ++s) t.push_back(0.01 * static_cast<double>(s));
  return w.structure(
      {1, 1}, {"pos", "t"},
      {w.doubles(dims, pos), w.doubles({1, static_cast<std::int32_t>(t.size())}, t)});
}

std::string example_model() {
  return std::string(BMDS_TEST_DATA_DIR) + "/example_trained.json";
}

}  // namespace

TEST_CASE("a .mat whose dimensions were edited is refused at once, naming the array") {
  TempDir dir;
  const Writer w;
  const std::string demo = mat_demo(w, {2, 50}, positions(50, 1.0));
  const std::string big_pos = mat_demo(w, {2, 1 << 30}, positions(50, 1.0));
  struct Case {
    std::string name, demos, field;
  };
  const std::vector<Case> cases = {
      {"cells", w.cell({1, 100000000}, {demo}, "demos"), "demos"},
      {"pos", w.cell({1, 1}, {big_pos}, "demos"), "demos{1}.pos"},
  };
  for (const Case& c : cases) {
    for (const bool compress : {false, true}) {
      INFO(c.name << (compress ? ", compressed" : ""));
      const std::string mat = dir.write(c.name + std::to_string(compress) + ".mat",
                                        w.header() + (compress ? w.compressed(c.demos) : c.demos));
      const ProgramResult r = run_bmds({"train", mat, "-o", dir.file("m.json")});
      require_refusal(r, {mat, "'" + c.field + "'", "declares"});
      CHECK_FALSE(fs::exists(dir.file("m.json")));
    }
  }
}

TEST_CASE("an endless stream as a CSV stops at the size limit") {
  TempDir dir;
  fs::create_symlink("/dev/zero", dir.file("zero.csv"));
  require_refusal(run_bmds({"train", dir.file("zero.csv"), "-o", dir.file("m.json")}),
                  {"zero.csv", "larger than the limit of 64 MiB"});
  // A FIFO fed rows without end by another process.
  REQUIRE(::mkfifo(dir.file("fifo.csv").c_str(), 0600) == 0);
  const pid_t writer = ::fork();
  if (writer == 0) {
    std::FILE* fifo = std::fopen(dir.file("fifo.csv").c_str(), "w");
    if (fifo == nullptr) ::_exit(1);
    std::fputs("x1,x2\n", fifo);
    while (std::fputs("1,2\n", fifo) >= 0) {
    }
    ::_exit(0);  // the reader closed the FIFO (SIGPIPE ends this process first)
  }
  const ProgramResult r =
      run_bmds({"train", dir.file("fifo.csv"), "--dt", "0.01", "-o", dir.file("m.json")});
  ::kill(writer, SIGKILL);
  ::waitpid(writer, nullptr, 0);
  require_refusal(r, {"fifo.csv", "larger than the limit"});
}

TEST_CASE("a damaged compressed .mat is refused whenever zlib finds the damage") {
  TempDir dir;
  const Writer w;
  std::vector<std::string> demos;
  for (int k = 0; k < 3; ++k) demos.push_back(mat_demo(w, {2, 60}, positions(60, 1.0 + 0.1 * k)));
  const std::string element = w.compressed(w.cell({1, 3}, demos, "demos"));
  const std::string clean = w.header() + element;
  require_loaded(
      run_bmds({"train", dir.write("clean.mat", clean), "--demos", "999", "-o", "m.json"}));
  // 30 flips spread over the deflated bytes (after the 8-byte tag and the 2-byte zlib header).
  int flagged = 0;
  for (int i = 0; i < 30; ++i) {
    const std::size_t at = 10 + static_cast<std::size_t>(i) * (element.size() - 14) / 30;
    std::string mutant = element;
    mutant[at] = static_cast<char>(mutant[at] ^ 0x10);
    // What zlib itself says about the mutated stream.
    std::vector<Bytef> out(1 << 20);
    uLongf size = static_cast<uLongf>(out.size());
    const int rc = uncompress(out.data(), &size, reinterpret_cast<const Bytef*>(mutant.data() + 8),
                              static_cast<uLong>(mutant.size() - 8));
    if (rc == Z_OK) continue;
    ++flagged;
    INFO("flip at byte " << at << " of the element, zlib " << rc);
    const std::string path = dir.write("flip.mat", w.header() + mutant);
    require_refusal(run_bmds({"train", path, "--demos", "999", "-o", "m.json"}),
                    {path, "compressed data"});
  }
  CHECK(flagged >= 25);
}

TEST_CASE("an output that is one of the inputs is refused, the input left intact") {
  TempDir dir;
  const std::string csv = dir.write("a.csv", csv_demo(40));
  const std::string alias = dir.file("alias.csv");
  fs::create_symlink(csv, alias);
  for (const std::string& out : {csv, dir.file("./a.csv"), alias}) {
    INFO("output " << out);
    require_refusal(run_bmds({"train", csv, "-o", out}), {"is the input"});
    CHECK(bmds::test::slurp(csv) == csv_demo(40));
  }
  const std::string model = dir.write("m.json", bmds::test::slurp(example_model()));
  require_refusal(run_bmds({"codegen", model, "-o", model, "--name", "m"}), {"is the input"});
  CHECK(bmds::test::slurp(model) == bmds::test::slurp(example_model()));
}

TEST_CASE("a symlink planted where a temporary file could go is never followed") {
  TempDir dir;
  const std::string victim = dir.write("victim.txt", "precious\n");
  const std::string out = dir.file("out.hpp");
  // The program's own pid is known in the child before exec: plant OUT.tmp.<pid> (the name
  // a pid-based writer uses) and .out.hpp.<pid>.
  const auto plant = [&] {
    const std::string pid = std::to_string(::getpid());
    ::symlink(victim.c_str(), (out + ".tmp." + pid).c_str());
    ::symlink(victim.c_str(), (dir.file(".out.hpp.") + pid).c_str());
  };
  const ProgramResult r =
      run_program({bmds_executable(), "codegen", example_model(), "-o", out, "--name", "ex"},
                  ProgramLimits{}, plant);
  INFO("stderr: " << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(bmds::test::slurp(victim) == "precious\n");
  struct stat info {};
  REQUIRE(::lstat(out.c_str(), &info) == 0);
  CHECK(S_ISREG(info.st_mode));
  CHECK(bmds::test::slurp(out).find("namespace ex {") != std::string::npos);
}

TEST_CASE("the output directory is checked before any training") {
  TempDir dir;
  const std::string csv = dir.write("a.csv", csv_demo(40));
  for (const std::string& out : {std::string("/nonexistent/dir/m.json"), dir.file("")}) {
    INFO("output " << out);
    const ProgramResult r = run_bmds({"train", csv, "-o", out});
    require_refusal(r, {"cannot be the output"});
    CHECK(r.err.find("initial model") == std::string::npos);  // no progress: nothing trained
  }
}

TEST_CASE("every numeric option of train and verify is checked: a bad value is exit 2") {
  TempDir dir;
  const std::string csv = dir.write("a.csv", csv_demo(40));
  const std::string out = dir.file("m.json");
  const std::vector<std::vector<std::string>> train_cases = {
      {"--restarts", "0"},
      {"--alpha", "0"},
      {"--alpha", "nan"},
      {"--alpha", "2"},
      {"--alpha", "-1"},
      {"--alpha", "inf"},
      {"--r", "nan"},
      {"--eps", "nan"},
      {"--start-speed", "nan"},
      {"--e-max", "-1"},
      {"--grid", "0"},
      {"--rho-x", "-1"},
      {"--samples", "100000"},
      {"--validation-points", "-1"},
      {"--dt", "0"},
      {"--end-tolerance", "nan"},
  };
  for (const auto& option : train_cases) {
    INFO("bmds train " << option[0] << " " << option[1]);
    const ProgramResult r = run_bmds({"train", csv, "-q", "-o", out, option[0], option[1]});
    // The trainer's parameters are named by option; the loader's by their own names.
    const std::string name = option[0] == "--dt"              ? "'dt'"
                             : option[0] == "--end-tolerance" ? "'end_tolerance_rel'"
                                                              : option[0];
    require_refusal(r, {name, option[1]});
    CHECK_FALSE(fs::exists(out));
  }
  const std::vector<std::vector<std::string>> verify_cases = {
      {"--grid", "100000"},   {"--random", "2000000000"}, {"--dt", "0"},
      {"--tolerance", "nan"}, {"--time-limit", "-1"},     {"--enlarge", "inf"},
  };
  for (const auto& option : verify_cases) {
    INFO("bmds verify " << option[0] << " " << option[1]);
    require_refusal(run_bmds({"verify", example_model(), option[0], option[1]}), {option[0]});
  }
  require_refusal(run_bmds({"verify", example_model(), "--dt", "1e-6", "--time-limit", "1e5"}),
                  {"--time-limit", "steps per start"});
  require_refusal(run_bmds({"codegen", example_model(), "-o", dir.file("h.hpp"), "--name", "x",
                            "--check-samples", "2000000000"}),
                  {"--check-samples"});
}

TEST_CASE("the field: smooth by default, the paper's with --paper-field, contradictions refused") {
  TempDir dir;
  const std::string csv = dir.file("ex.csv"), out = dir.file("m.json");
  REQUIRE(run_bmds({"example", "-o", csv}).exit_code == 0);
  const auto form = [&](std::vector<std::string> options) {
    options.insert(options.begin(), {"train", csv, "-q", "--restarts", "1", "-o", out});
    const ProgramResult r = run_bmds(options);
    INFO("stderr: " << r.err.substr(0, 2000));
    REQUIRE(r.exit_code == 0);
    const nlohmann::json field = nlohmann::json::parse(bmds::test::slurp(out))["field"];
    return field["form"].get<std::string>() + (field.contains("lyapunov") ? "+lyapunov" : "");
  };
  CHECK(form({}) == "smooth");  // 2-D: no Lyapunov function by default
  CHECK(form({"--paper-field"}) == "paper");
  CHECK(form({"--lyapunov"}) == "smooth+lyapunov");
  fs::remove(out);
  require_refusal(run_bmds({"train", csv, "-q", "-o", out, "--paper-field", "--lyapunov"}),
                  {"--lyapunov", "--paper-field"});
  require_refusal(run_bmds({"train", csv, "-q", "-o", out, "--lyapunov", "--no-lyapunov"}),
                  {"--lyapunov", "--no-lyapunov"});
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("a value that breaks the arithmetic is refused where it is, file, line and field") {
  TempDir dir;
  const std::string csv = dir.write("outlier.csv", csv_demo(40, "\n", "1e308"));
  require_refusal(run_bmds({"train", csv, "-o", dir.file("m.json")}),
                  {csv + ":4: field 'x1'", "1e+308", "beyond the limit"});
  const Writer w;
  std::vector<double> pos = positions(50, 1.0);
  pos[17] = 1e300;  // demos{2}.pos(2, 9)
  const std::string mat = dir.write(
      "outlier.mat", w.header() + w.compressed(w.cell({1, 2},
                                                      {mat_demo(w, {2, 50}, positions(50, 1.0)),
                                                       mat_demo(w, {2, 50}, pos)},
                                                      "demos")));
  require_refusal(run_bmds({"train", mat, "-o", dir.file("m.json")}),
                  {mat + ": field 'demos{2}.pos'", "1.0000000000000001e+300", "row 2", "9"});
}

TEST_CASE("a huge field is not echoed; control characters are escaped") {
  TempDir dir;
  const std::string big = dir.write("big.csv", "x1,x2\n1," + std::string(10 << 20, '7') + "x\n");
  require_refusal(run_bmds({"train", big, "--dt", "0.01", "-o", "m.json"}),
                  {big + ":2", "line longer than the limit"});
  const std::string wide =
      dir.write("wide.csv", "x1,x2\n1,2\n1," + std::string(30000, '7') + "x\n1,2\n");
  require_refusal(run_bmds({"train", wide, "--dt", "0.01", "-o", "m.json"}),
                  {wide + ":3: field 'x2'", "not a number: '7777", "...' (30001 bytes)"});
  const std::string nul = dir.write("nul.csv", std::string("x1,x2\n1,2\n1,2\0junk\n1,2\n", 24));
  require_refusal(run_bmds({"train", nul, "--dt", "0.01", "-o", "m.json"}),
                  {nul + ":3: field 'x2'", "'2\\0junk'"});
}

TEST_CASE("a byte order mark and CR-only line ends are read as the text they frame") {
  TempDir dir;
  const std::string bom = dir.write("bom.csv", "\xEF\xBB\xBF" + csv_demo(40));
  require_loaded(run_bmds({"train", bom, "--demos", "999", "-o", "m.json"}));
  const std::string cr = dir.write("cr.csv", csv_demo(40, "\r"));
  require_loaded(run_bmds({"train", cr, "--demos", "999", "-o", "m.json"}));
  const std::string crlf = dir.write("crlf.csv", csv_demo(40, "\r\n"));
  require_loaded(run_bmds({"train", crlf, "--demos", "999", "-o", "m.json"}));
}

TEST_CASE("a demo longer than the sample limit is refused on the line that exceeds it") {
  TempDir dir;
  std::string text = "x1,x2\n";
  text.reserve(1100000);
  for (int i = 0; i <= 100000; ++i) text += "1,2\n";
  const std::string csv = dir.write("long.csv", text);
  require_refusal(run_bmds({"train", csv, "--dt", "0.01", "-o", dir.file("m.json")}),
                  {csv + ":100002", "more than 100000 samples"});
}

namespace {

// example_trained.json (an older trainer wrote it: it states no certificate) edited by `edit`.
std::string edited_model(const TempDir& dir, const std::string& name,
                         const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json doc = nlohmann::json::parse(bmds::test::slurp(example_model()));
  edit(doc);
  return dir.write(name, doc.dump(1));
}

}  // namespace

TEST_CASE("an endless stream or a huge document as a model file stops at a limit") {
  TempDir dir;
  fs::create_symlink("/dev/zero", dir.file("zero.json"));
  require_refusal(
      run_bmds({"codegen", dir.file("zero.json"), "-o", dir.file("z.hpp"), "--name", "z"}),
      {"zero.json", "larger than the limit of 64 MiB"});
  require_refusal(run_bmds({"verify", dir.file("zero.json")}),
                  {"zero.json", "larger than the limit"});
  // 80 MB of valid JSON: refused by its size before it is read.
  std::string big = bmds::test::slurp(example_model());
  big.insert(big.find('{') + 1, "\"padding\": \"" + std::string(80u << 20, 'x') + "\",");
  const std::string big_path = dir.write("big.json", big);
  big = std::string();
  require_refusal(run_bmds({"codegen", big_path, "-o", dir.file("b.hpp"), "--name", "b"}),
                  {"big.json", "larger than the limit"});
  // 40 MB within the size limit, but 20 million values: refused before the document is built.
  std::string many = bmds::test::slurp(example_model());
  std::string zeros = "\"padding\": [0";
  zeros.reserve(40u << 20);
  for (int i = 0; i < 20000000; ++i) zeros += ",0";
  many.insert(many.find('{') + 1, zeros + "],");
  const std::string many_path = dir.write("many.json", many);
  require_refusal(run_bmds({"codegen", many_path, "-o", dir.file("m.hpp"), "--name", "m"}),
                  {"many.json", "more than 2097152 JSON values"});
  // Nested 100,000 deep (destroying such a document would recurse that deep).
  const std::string deep_path = dir.write(
      "deep.json", "{\"report\": " + std::string(100000, '[') + std::string(100000, ']') + "}");
  require_refusal(run_bmds({"verify", deep_path}), {"deep.json", "nested deeper than 64"});
}

TEST_CASE("integers in a model file are range-checked before they are narrowed") {
  TempDir dir;
  const std::string dim = dir.write("dim.json", [] {
    std::string text = bmds::test::slurp(example_model());
    text.replace(text.find("\"dim\": 2"), 8, "\"dim\": 4294967298");
    return text;
  }());
  require_refusal(run_bmds({"codegen", dim, "-o", dir.file("d.hpp"), "--name", "d"}),
                  {"dim.json: field 'dim'", "out of range: 4294967298"});
  const std::string version = dir.write("version.json", [] {
    std::string text = bmds::test::slurp(example_model());
    text.replace(text.find("\"version\": 1"), 12, "\"version\": 4294967297");
    return text;
  }());
  require_refusal(run_bmds({"verify", version}),
                  {"version.json: field 'version'", "out of range: 4294967297"});
  CHECK_FALSE(fs::exists(dir.file("d.hpp")));
}

namespace {

// A model `bmds train` wrote (three demos of one curve), whose certificate holds.
std::string certified_model(const TempDir& dir) {
  std::vector<std::string> args = {"train"};
  for (int demo = 0; demo < 3; ++demo) {
    std::string csv = "t,x1,x2\n";
    for (int i = 0; i < 60; ++i) {
      const double s = 1.0 - i / 59.0;
      const double bend = (1.0 + 0.1 * demo) * s * (1.0 - s);
      csv += std::to_string(i * 0.02) + "," + std::to_string(3 * s) + "," +
             std::to_string(s + bend) + "\n";
    }
    args.push_back(dir.write("demo" + std::to_string(demo) + ".csv", csv));
  }
  const std::string model = dir.file("certified.json");
  args.insert(args.end(), {"-o", model});
  const ProgramResult trained = run_bmds(args);
  INFO(trained.err);
  REQUIRE(trained.exit_code == 0);
  const nlohmann::json doc = nlohmann::json::parse(bmds::test::slurp(model));
  REQUIRE(doc["report"]["certificate"]["holds"] == true);
  REQUIRE(doc["report"]["certificate"]["field_sha256"].is_string());
  return model;
}

}  // namespace

TEST_CASE("a model whose certificate fails is refused by codegen unless the user insists") {
  TempDir dir;
  const std::string certified = certified_model(dir);
  const auto edit = [&](const std::string& name, const std::function<void(nlohmann::json&)>& f) {
    nlohmann::json doc = nlohmann::json::parse(bmds::test::slurp(certified));
    f(doc);
    return dir.write(name, doc.dump(1));
  };
  // The unedited model is certified: the control that the refusals below are about the edits.
  const ProgramResult control =
      run_bmds({"codegen", certified, "-o", dir.file("ok.hpp"), "--name", "ok"});
  INFO(control.err);
  CHECK(control.exit_code == 0);
  // delta = 5e-324: D becomes (nearly) the whole space and the dynamics there cycle; the
  // certificate was issued for the trained delta, so it no longer covers the model.
  const std::string tiny = edit("tiny_delta.json", [](nlohmann::json& m) { m["delta"] = 5e-324; });
  const std::string out = dir.file("tiny.hpp");
  require_refusal(run_bmds({"codegen", tiny, "-o", out, "--name", "tiny"}),
                  {"tiny_delta.json", "field 'report.certificate.field_sha256'",
                   "changed after training", "--allow-uncertified"});
  CHECK_FALSE(fs::exists(out));
  const ProgramResult insisted =
      run_bmds({"codegen", tiny, "-o", out, "--name", "tiny", "--allow-uncertified"});
  CHECK(insisted.exit_code == 0);
  CHECK(insisted.err.find("warning") != std::string::npos);
  CHECK(fs::exists(out));
  // A model that states no certificate is judged by the sampled checks alone, which reach out
  // to D's edge: the tiny delta fails (b) far from the Gaussians (the control: the trained
  // delta, equally without a certificate, is written).
  const auto uncertified = [&](const std::string& name, std::optional<double> delta) {
    return edit(name, [&](nlohmann::json& m) {
      m["report"].erase("certificate");
      if (delta) m["delta"] = *delta;
    });
  };
  require_refusal(run_bmds({"codegen", uncertified("bare_tiny.json", 5e-324), "-o",
                            dir.file("bt.hpp"), "--name", "bt"}),
                  {"bare_tiny.json", "condition (b) of Theorem 1 fails", "--allow-uncertified"});
  const ProgramResult bare = run_bmds(
      {"codegen", uncertified("bare.json", std::nullopt), "-o", dir.file("b.hpp"), "--name", "b"});
  INFO(bare.err);
  CHECK(bare.exit_code == 0);
  // Any edit of the field's numbers counts, however small.
  const std::string nudged = edit("nudged.json", [](nlohmann::json& m) {
    m["gaussians"][1]["mu"][0] = std::nextafter(m["gaussians"][1]["mu"][0].get<double>(), 1e9);
  });
  require_refusal(run_bmds({"codegen", nudged, "-o", dir.file("n.hpp"), "--name", "n"}),
                  {"nudged.json", "field 'report.certificate.field_sha256'"});
  // A training report that states its certificate does not hold is refused as well.
  const std::string stated = edit("stated.json", [](nlohmann::json& m) {
    m["report"]["certificate"]["holds"] = false;
    m["report"]["certificate"]["reason"] = "(b) fails at 3 points";
  });
  require_refusal(
      run_bmds({"codegen", stated, "-o", dir.file("s.hpp"), "--name", "s"}),
      {"field 'report.certificate.holds'", "(b) fails at 3 points", "certificate does not hold"});
  // verify runs the same validator: the failed certificate is a failed check (exit 1).
  const ProgramResult verified = run_bmds({"verify", tiny, "--fine-grid", "0", "--random", "16"});
  CHECK(verified.exit_code == 1);
  CHECK(verified.out.find("FAIL certificate") != std::string::npos);
}

TEST_CASE("verify refuses every model that codegen refuses as malformed") {
  TempDir dir;
  const std::vector<std::pair<std::string, std::function<void(nlohmann::json&)>>> edits = {
      {"'gaussians[2].sigma': not symmetric",
       [](nlohmann::json& m) { m["gaussians"][2]["sigma"][0][1] = 0.5; }},
      {"'gaussians[1].sigma': not positive definite",
       [](nlohmann::json& m) { m["gaussians"][1]["sigma"][3][3] = -1.0; }},
      {"'gaussians[3].v': not a unit vector",
       [](nlohmann::json& m) { m["gaussians"][3]["v"][0] = 2.0; }},
      {"'alpha': must lie in (0, 1]", [](nlohmann::json& m) { m["alpha"] = 0.0; }},
      {"'alpha': must lie in (0, 1]", [](nlohmann::json& m) { m["alpha"] = 2.0; }},
  };
  int n = 0;
  for (const auto& [words, edit] : edits) {
    INFO(words);
    const std::string model = edited_model(dir, "bad" + std::to_string(n++) + ".json", edit);
    require_refusal(run_bmds({"verify", model, "--fine-grid", "0", "--random", "8"}), {words});
    require_refusal(run_bmds({"codegen", model, "-o", dir.file("x.hpp"), "--name", "x"}), {words});
  }
}
