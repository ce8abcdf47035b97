// Unit tests of the trainer's steps: preprocessing, alignment, Eq. 13 fits, the target
// Gaussian, packing, the error measure, pattern detection, SHA-256, model files.
#include <unistd.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "bmds/model/input_error.hpp"
#include "bmds/model/model_file.hpp"
#include "bmds/model/packed_model.hpp"
#include "bmds/model/sha256.hpp"
#include "bmds/runtime/evaluate.hpp"
#include "bmds/trainer/accuracy.hpp"
#include "bmds/trainer/gaussian_fit.hpp"
#include "bmds/trainer/patterns.hpp"
#include "bmds/trainer/random.hpp"
#include "bmds/trainer/training_data.hpp"

using namespace bmds::model;
using namespace bmds::trainer;

namespace {

// A 2-D demo along a straight line to `end`, speed rising from rest.
Demonstration line_demo(const Eigen::Vector2d& start, const Eigen::Vector2d& end, int samples,
                        double dt) {
  Demonstration demo;
  demo.source = "line";
  demo.pos.resize(2, samples);
  demo.time.resize(samples);
  for (int s = 0; s < samples; ++s) {
    const double u = static_cast<double>(s) / (samples - 1);
    const double phase = u * u * (3.0 - 2.0 * u);  // smooth start, smooth (but non-zero) end
    demo.pos.col(s) = start + (0.98 * phase + 0.02 * u) * (end - start);
    demo.time[s] = s * dt;
  }
  return demo;
}

Demonstrations three_lines() {
  return {line_demo({-10, 5}, {1, 2}, 200, 0.01), line_demo({-11, 4}, {1, 2}, 220, 0.01),
          line_demo({-9, 6}, {1, 2}, 180, 0.012)};
}

}  // namespace

TEST_CASE("preprocess shifts to the mean end point and drops the slow start") {
  TrainParameters params;
  const PreprocessedDemos pre = preprocess(three_lines(), params);
  CHECK(pre.target.isApprox(Eigen::Vector2d(1, 2)));
  for (size_t i = 0; i < pre.pos.size(); ++i) {
    CHECK(pre.pos[i].col(pre.pos[i].cols() - 1).norm() < 1e-12);  // ends at the origin
    CHECK(pre.dropped_leading[i] > 0);                            // starts at rest
    const Eigen::VectorXd speed = pre.vel[i].colwise().norm().transpose();
    CHECK(speed[0] >= params.start_speed_fraction * speed.maxCoeff());
  }
  CHECK(pre.starts[0].isApprox(Eigen::Vector2d(-11, 3)));  // the untrimmed first point, centred
  CHECK(pre.diag > 0.0);
}

TEST_CASE("preprocess replaces LASA's zero velocity padding and warns on pauses") {
  Demonstrations demos = three_lines();
  for (Demonstration& d : demos) {
    d.vel.resize(2, d.pos.cols());
    for (Eigen::Index s = 0; s + 1 < d.pos.cols(); ++s) {
      d.vel.col(s) = (d.pos.col(s + 1) - d.pos.col(s)) / (d.time[s + 1] - d.time[s]);
    }
    d.vel.col(d.pos.cols() - 1).setZero();  // LASA's padding
  }
  demos[1].vel.col(100).setZero();  // a pause mid-motion
  const PreprocessedDemos pre = preprocess(demos, TrainParameters{});
  const Eigen::MatrixXd& v0 = pre.vel[0];
  CHECK(v0.col(v0.cols() - 1) == v0.col(v0.cols() - 2));
  CHECK(pre.dropped_stationary[1] == 1);
  REQUIRE(pre.warnings.size() == 1);
  CHECK(pre.warnings[0].find("assumption 1") != std::string::npos);
}

TEST_CASE("align resamples every demo at T instants, reversed (index 0 = target end)") {
  const PreprocessedDemos pre = preprocess(three_lines(), TrainParameters{});
  const AlignedDemos al = align(pre, 50);
  REQUIRE(al.num_samples == 50);
  REQUIRE(al.num_demos == 3);
  for (int i = 0; i < 3; ++i) {
    CHECK(al.pos[0].col(i) ==
          pre.pos[static_cast<size_t>(i)].col(pre.pos[static_cast<size_t>(i)].cols() - 1));
    CHECK(al.pos[49].col(i) == pre.pos[static_cast<size_t>(i)].col(0));
  }
  // On a straight line every aligned point stays on the line.
  for (int t = 0; t < 50; ++t) {
    const Eigen::Vector2d p = al.pos[static_cast<size_t>(t)].col(0);
    const Eigen::Vector2d dir(11, -3);
    CHECK(std::abs(p.x() * dir.y() - p.y() * dir.x()) < 1e-9);
  }
  CHECK_THROWS(align(pre, 3));
}

TEST_CASE("fit_gaussian: SPD covariance, Eq. 7 quantities, regularization") {
  const PreprocessedDemos pre = preprocess(three_lines(), TrainParameters{});
  const AlignedDemos al = align(pre, 50);
  TrainParameters params;
  const FitContext ctx{al, params, pre.diag, pre.v_max};
  const GaussianRecord g = fit_gaussian(ctx, 10, 12);
  CHECK(g.first_sample == 11);
  CHECK(g.last_sample == 13);
  Eigen::LLT<Eigen::MatrixXd> llt(g.sigma);
  CHECK(llt.info() == Eigen::Success);
  const Eigen::MatrixXd sxx = g.sigma.topLeftCorner(2, 2);
  const Eigen::MatrixXd svx = g.sigma.bottomLeftCorner(2, 2);
  CHECK((g.A * sxx - svx).norm() < 1e-9 * svx.norm() + 1e-12);  // A = Svx Sxx^-1
  CHECK((g.B - (g.mu.tail(2) - g.A * g.mu.head(2))).norm() < 1e-12 * (1 + g.B.norm()));  // B
  CHECK(std::abs(g.v.norm() - 1.0) < 1e-12);
  CHECK(g.v.dot(g.mu.tail(2)) > 0.0);  // along the motion
  // The regularization floor: the smallest eigenvalue of Sxx is at least (rho_x L)^2.
  const double floor = std::pow(params.rho_x * pre.diag, 2);
  CHECK(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sxx).eigenvalues().minCoeff() >=
        floor * (1 - 1e-12));
}

TEST_CASE("the target Gaussian satisfies (e), is SPD, and its bias makes f(0) vanish (a)") {
  const PreprocessedDemos pre = preprocess(three_lines(), TrainParameters{});
  const AlignedDemos al = align(pre, 50);
  TrainParameters params;
  const FitContext ctx{al, params, pre.diag, pre.v_max};
  double radius = 0.0;
  GaussianRecord g1 = fit_target_gaussian(ctx, 0, 1, &radius);
  const GaussianRecord g2 = fit_gaussian(ctx, 2, 2);
  set_target_bias(g1, {&g2});
  CHECK(g1.mu.head(2).isZero(0.0));
  CHECK(radius > 0.0);
  const Eigen::MatrixXd sym = 0.5 * (g1.A + g1.A.transpose());
  CHECK(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sym).eigenvalues().maxCoeff() <=
        -params.a1_clip * spectral_radius(g1.A) * 0.99);
  CHECK(Eigen::LLT<Eigen::MatrixXd>(g1.sigma).info() == Eigen::Success);
  const PackedModel packed = pack_model(Eigen::Vector2d::Zero(), {g1, g2}, 1e-9);
  const PackedView view = packed.view();
  const double zero[2] = {0.0, 0.0};
  const auto ev = bmds::evaluate_centred(view, zero);
  CHECK(ev.region == 1);
  CHECK(ev.velocity.norm() <= 1e-13 * g2.B.norm());
}

TEST_CASE("pack_model stores what makes log_density equal the Gaussian log-pdf") {
  bmds::trainer::Random rng(42);
  INFO("seed 42");
  for (int trial = 0; trial < 20; ++trial) {
    const int d = 1 + static_cast<int>(rng.index(6));
    Eigen::MatrixXd m(2 * d, 2 * d);
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = rng.normal();
    GaussianRecord g;
    g.sigma = m * m.transpose() + Eigen::MatrixXd::Identity(2 * d, 2 * d);
    g.mu = Eigen::VectorXd::Random(2 * d);
    g.A = Eigen::MatrixXd::Random(d, d);
    g.B = Eigen::VectorXd::Random(d);
    g.v = Eigen::VectorXd::Random(d).normalized();
    const PackedModel packed = pack_model(Eigen::VectorXd::Zero(d), {g}, 0.1);
    const Eigen::MatrixXd sxx = g.sigma.topLeftCorner(d, d);
    const Eigen::VectorXd x = Eigen::VectorXd::Random(d) * 3.0;
    const Eigen::VectorXd diff = x - g.mu.head(d);
    const double want = -0.5 * d * std::log(2 * M_PI) - 0.5 * std::log(sxx.determinant()) -
                        0.5 * diff.dot(sxx.inverse() * diff);
    CHECK(bmds::log_density(packed.view(), 0, x.data()) == Approx(want).epsilon(1e-12));
  }
  GaussianRecord bad;
  bad.sigma = -Eigen::MatrixXd::Identity(2, 2);
  bad.mu = Eigen::VectorXd::Zero(2);
  bad.A = Eigen::MatrixXd::Zero(1, 1);
  bad.B = bad.v = Eigen::VectorXd::Zero(1);
  CHECK_THROWS_WITH(pack_model(Eigen::VectorXd::Zero(1), {bad}, 0.1),
                    Catch::Contains("not positive definite"));
}

TEST_CASE("error_term matches Eq. 3 on hand-computed cases") {
  TrainParameters p;
  const Eigen::Vector2d xd(3, 4);  // |xd| = 5
  CHECK(error_term(xd, xd, p) == Approx(0.6 * std::pow(1 - 25 / (25 + 1e-4), 2)).margin(1e-15));
  // Opposite direction, same speed: cos = -1 -> r (1 + 25/(25+eps))^2 + q |2 xd|^2/(25+eps).
  const double norms = 25 + 1e-4;
  CHECK(error_term(xd, -xd, p) == Approx(0.6 * std::pow(1 + 25 / norms, 2) + 0.4 * 100 / norms));
  // A zero prediction: the cosine term is 1, the magnitude term |xd|^2 / eps.
  CHECK(error_term(xd, Eigen::Vector2d::Zero(), p) == Approx(0.6 + 0.4 * 25 / 1e-4));
}

TEST_CASE("pattern_groups links similar demos and separates opposite ones") {
  Eigen::MatrixXd sim(4, 4);
  sim << 1, 0.9, -0.5, -0.6,  //
      0.9, 1, -0.4, -0.7,     //
      -0.5, -0.4, 1, 0.8,     //
      -0.6, -0.7, 0.8, 1;
  const auto groups = pattern_groups(sim, 0.2);
  REQUIRE(groups.size() == 2);
  CHECK(groups[0] == std::vector<int>{0, 1});
  CHECK(groups[1] == std::vector<int>{2, 3});
  CHECK(pattern_groups(sim, -0.9).size() == 1);
}

TEST_CASE("SHA-256 matches the FIPS 180-2 test vectors") {
  CHECK(Sha256::hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(Sha256::hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(Sha256::hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  Sha256 chunked;
  const std::string a(1000, 'a');
  for (int i = 0; i < 1000; ++i) chunked.update(a);
  CHECK(chunked.hex_digest() == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("Random's streams are portable: the engines' reference outputs and our transforms") {
  std::mt19937_64 engine(5489u);
  engine.discard(9999);
  CHECK(engine() == 9981545732273789042ULL);  // required by the C++ standard
  bmds::SplitMix64 splitmix(0);  // the reference implementation's first outputs from state 0
  CHECK(splitmix() == 0xe220a8397b1dcdafULL);
  CHECK(splitmix() == 0x6e789e6aa1b965f4ULL);
  CHECK(splitmix() == 0x06c45d188009454fULL);
  CHECK(Random::mix(0) == 0xe220a8397b1dcdafULL);  // the trainer seeds mt19937_64 with it
  Random a(7), b(7), c(8);
  const double ua = a.uniform();
  CHECK(ua == b.uniform());
  CHECK(ua != c.uniform());
  for (int i = 0; i < 1000; ++i) {
    const double u = a.uniform();
    CHECK(u >= 0.0);
    CHECK(u < 1.0);
  }
}

TEST_CASE("model files round-trip exactly and name the bad field") {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "bmds_model_file_test";
  std::filesystem::create_directories(dir);
  ModelFile m;
  m.dim = 2;
  m.target = Eigen::Vector2d(0.1, 1.0 / 3.0);
  m.delta = 1.234567890123456e-7;
  GaussianRecord g;
  g.mu = Eigen::Vector4d(std::nextafter(1.0, 2.0), -0.0, 1e-300, 3.0);
  g.sigma = Eigen::Matrix4d::Identity() * (1.0 / 7.0);
  g.A = -Eigen::Matrix2d::Identity() * M_PI;
  g.B = Eigen::Vector2d(5e-324, 2.0);
  g.v = Eigen::Vector2d(1, 0);
  g.first_sample = 1;
  g.last_sample = 2;
  m.gaussians = {g};
  const std::string path = (dir / "m.json").string();
  write_model_file(path, m);
  const ModelFile back = read_model_file(path);
  CHECK(back.target == m.target);
  CHECK(back.delta == m.delta);
  CHECK(back.gaussians[0].mu == g.mu);
  CHECK(back.gaussians[0].sigma == g.sigma);
  CHECK(back.gaussians[0].A == g.A);
  CHECK(back.gaussians[0].B == g.B);
  CHECK(back.gaussians[0].first_sample == 1);
  CHECK_FALSE(std::filesystem::exists(path + ".tmp." + std::to_string(::getpid())));

  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("\"B\"");
  REQUIRE(at != std::string::npos);
  std::string broken = text;
  broken.replace(at, 3, "\"Q\"");
  const std::string bad = (dir / "bad.json").string();
  std::ofstream(bad) << broken;
  CHECK_THROWS_WITH(read_model_file(bad),
                    Catch::Contains("gaussians[0].B") && Catch::Contains("missing"));
  std::ofstream(bad) << "{\"format\": \"something\"}";
  CHECK_THROWS_WITH(read_model_file(bad), Catch::Contains("format"));
  CHECK_THROWS_AS(read_model_file((dir / "absent.json").string()), InputError);
  std::filesystem::remove_all(dir);
}
