// POST /api/linearize and POST /api/lqr against oracles: finite differences of the model's step,
// and the DARE residual and gain formula evaluated on the returned P.
#include <cmath>

#include "quadlab/lqr.hpp"
#include "quadlab/model.hpp"
#include "server_fixture.hpp"

namespace quadlab::test {
namespace {

using nlohmann::json;

template <int R, int C>
Eigen::Matrix<double, R, C> matrix_of(const json& rows) {
  Eigen::Matrix<double, R, C> m;
  EXPECT_EQ(rows.size(), std::size_t(R));
  for (int i = 0; i < R; ++i) {
    EXPECT_EQ(rows[i].size(), std::size_t(C));
    for (int j = 0; j < C; ++j) m(i, j) = rows[i][j].get<double>();
  }
  return m;
}

json post_ok(httplib::Client& cli, const char* path, const json& body) {
  const auto res = post_json(cli, path, body);
  EXPECT_TRUE(res);
  if (!res) return nullptr;
  EXPECT_EQ(res->status, 200) << res->body;
  return body_json(res);
}

// Central differences of F(z, u); step h ≈ eps^(1/3) keeps the error near 1e-10.
Jacobians finite_differences(const PlanarQuadrotor& model, const Vec6& z, const Vec2& u) {
  const double h = 6e-6;
  Jacobians J;
  for (int j = 0; j < 6; ++j) {
    Vec6 dz = Vec6::Zero();
    dz[j] = h;
    J.A.col(j) = (model.step(z + dz, u) - model.step(z - dz, u)) / (2 * h);
  }
  for (int j = 0; j < 2; ++j) {
    Vec2 du = Vec2::Zero();
    du[j] = h;
    J.B.col(j) = (model.step(z, u + du) - model.step(z, u - du)) / (2 * h);
  }
  return J;
}

TEST_F(ServerTest, LinearizeMatchesFiniteDifferences) {
  for (const char* integrator : {"euler", "rk4"}) {
    const json body = {{"model", {{"mass", 0.8}, {"dt", 0.02}, {"integrator", integrator}}},
                       {"z", {0.3, -0.2, 1.0, 0.4, 0.7, -1.1}},
                       {"u", {3.5, 2.0}}};
    const json r = post_ok(cli_, "/api/linearize", body);
    ModelParams params;
    params.mass = 0.8;
    params.dt = 0.02;
    params.integrator = std::string(integrator) == "rk4" ? Integrator::rk4 : Integrator::euler;
    Vec6 z;
    z << 0.3, -0.2, 1.0, 0.4, 0.7, -1.1;
    const Jacobians fd = finite_differences(PlanarQuadrotor(params), z, Vec2(3.5, 2.0));
    EXPECT_LT((matrix_of<6, 6>(r["A"]) - fd.A).cwiseAbs().maxCoeff(), 1e-7) << integrator;
    EXPECT_LT((matrix_of<6, 2>(r["B"]) - fd.B).cwiseAbs().maxCoeff(), 1e-7) << integrator;
  }
}

TEST_F(ServerTest, LinearizeDefaultsToHoverAtTheOrigin) {
  const json r = post_ok(cli_, "/api/linearize", json::object());
  const PlanarQuadrotor model;
  const Jacobians fd = finite_differences(model, Vec6::Zero(), model.hover());
  EXPECT_LT((matrix_of<6, 6>(r["A"]) - fd.A).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((matrix_of<6, 2>(r["B"]) - fd.B).cwiseAbs().maxCoeff(), 1e-7);
}

TEST_F(ServerTest, LqrSolvesTheDare) {
  const json body = {{"Q", {50, 5, 80, 5, 20, 1}}, {"R", {0.5, 2}}, {"model", {{"integrator", "rk4"}}}};
  const json r = post_ok(cli_, "/api/lqr", body);
  EXPECT_EQ(r["status"], "converged");
  EXPECT_GE(r["iterations"].get<int>(), 1);
  const json lin = post_ok(cli_, "/api/linearize", {{"model", body["model"]}});
  const Mat6 A = matrix_of<6, 6>(lin["A"]);
  const Mat62 B = matrix_of<6, 2>(lin["B"]);
  Vec6 q;
  q << 50, 5, 80, 5, 20, 1;
  const Mat6 Q = q.asDiagonal();
  const Mat2 R = Vec2(0.5, 2).asDiagonal();
  const Mat6 P = matrix_of<6, 6>(r["P"]);
  const Mat26 K = matrix_of<2, 6>(r["K"]);
  // P solves the DARE, is symmetric positive definite, and K is its gain −(BᵀPB + R)⁻¹BᵀPA.
  EXPECT_LT(dare_residual(A, B, Q, R, P).cwiseAbs().maxCoeff(), 1e-8 * P.cwiseAbs().maxCoeff());
  EXPECT_LT((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-9 * P.cwiseAbs().maxCoeff());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat6>(P).eigenvalues().minCoeff(), 0.0);
  EXPECT_LT((K - lqr_gain(A, B, R, P)).cwiseAbs().maxCoeff(), 1e-9);
  // The spectrum is that of A + BK and lies inside the unit circle.
  const Eigen::EigenSolver<Mat6> eig(A + B * K);
  double radius = 0;
  for (int i = 0; i < 6; ++i) radius = std::max(radius, std::abs(eig.eigenvalues()[i]));
  EXPECT_NEAR(r["spectral_radius"].get<double>(), radius, 1e-9);
  EXPECT_LT(radius, 1.0);
  ASSERT_EQ(r["eigenvalues"].size(), 6u);
  double largest = 0;
  for (const json& e : r["eigenvalues"]) largest = std::max(largest, std::hypot(e[0].get<double>(), e[1].get<double>()));
  EXPECT_NEAR(largest, radius, 1e-9);
}

TEST_F(ServerTest, LinearizeAndLqrValidateTheirFields) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"model": {"mass": -1}})", "model.mass"},
      {R"({"model": {"dt": 1e999}})", "model.dt"},
      {R"({"z": [0, 0, 0]})", "z"},
      {R"({"z": [0, 0, 0, 0, "NaN", 0]})", "z[4]"},
      {R"({"u": [1, 1e7]})", "u[1]"},
      {R"({"zz": 1})", "zz"},
  };
  for (const auto& [body, field] : cases) {
    expect_error(cli_.Post("/api/linearize", body, "application/json"), 422, "invalid_field", field);
    expect_error(cli_.Post("/api/lqr", body, "application/json"), 422, "invalid_field", field);
  }
  expect_error(cli_.Post("/api/lqr", R"({"R": [1, 0]})", "application/json"), 422, "invalid_field", "R[1]");
  expect_error(cli_.Post("/api/lqr", R"({"Q": [1, 1, -1, 1, 1, 1]})", "application/json"), 422, "invalid_field", "Q[2]");
  expect_error(cli_.Post("/api/linearize", R"({"Q": [1, 1, 1, 1, 1, 1]})", "application/json"), 422, "invalid_field", "Q");
}

}  // namespace
}  // namespace quadlab::test
