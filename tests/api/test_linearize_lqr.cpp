// POST /api/linearize and POST /api/lqr against oracles: finite differences of the model's step,
// and the plain Riccati recursion iterated to its fixed point in the test.
#include <cmath>

#include <Eigen/Eigenvalues>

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

// The oracle for P: the plain Riccati recursion P ← Q + AᵀPA − AᵀPB(R + BᵀPB)⁻¹BᵀPA from P = Q,
// iterated to convergence, on A and B from finite differences of the model's step. It shares no
// code with the server's DARE solver.
Mat6 riccati_fixed_point(const Mat6& A, const Mat62& B, const Mat6& Q, const Mat2& R) {
  Mat6 P = Q;
  for (int i = 0; i < 1000000; ++i) {
    const Mat26 BtPA = B.transpose() * P * A;
    const Mat6 next = Q + A.transpose() * P * A - BtPA.transpose() * (R + B.transpose() * P * B).inverse() * BtPA;
    const double change = (next - P).cwiseAbs().maxCoeff();
    P = 0.5 * (next + next.transpose());
    if (change < 1e-13 * P.cwiseAbs().maxCoeff()) return P;
  }
  ADD_FAILURE() << "the Riccati recursion did not converge";
  return P;
}

TEST_F(ServerTest, LqrMatchesTheRiccatiRecursion) {
  const json body = {{"Q", {50, 5, 80, 5, 20, 1}}, {"R", {0.5, 2}}, {"model", {{"integrator", "rk4"}}}};
  const json r = post_ok(cli_, "/api/lqr", body);
  EXPECT_EQ(r["status"], "converged");
  EXPECT_GE(r["iterations"].get<int>(), 1);
  ModelParams params;
  params.integrator = Integrator::rk4;
  const PlanarQuadrotor model(params);
  const Jacobians J = finite_differences(model, Vec6::Zero(), model.hover());
  Vec6 q;
  q << 50, 5, 80, 5, 20, 1;
  const Mat6 Q = q.asDiagonal();
  const Mat2 R = Vec2(0.5, 2).asDiagonal();
  const Mat6 P_oracle = riccati_fixed_point(J.A, J.B, Q, R);
  const Mat26 K_oracle = -(R + J.B.transpose() * P_oracle * J.B).inverse() * J.B.transpose() * P_oracle * J.A;

  const Mat6 P = matrix_of<6, 6>(r["P"]);
  const Mat26 K = matrix_of<2, 6>(r["K"]);
  EXPECT_LT((P - P_oracle).cwiseAbs().maxCoeff(), 1e-6 * P_oracle.cwiseAbs().maxCoeff()) << "P\n" << P << "\noracle\n" << P_oracle;
  EXPECT_LT((K - K_oracle).cwiseAbs().maxCoeff(), 1e-6 * K_oracle.cwiseAbs().maxCoeff()) << "K\n" << K << "\noracle\n" << K_oracle;
  // The spectrum is that of A + BK and lies inside the unit circle.
  const Eigen::EigenSolver<Mat6> eig(J.A + J.B * K_oracle);
  double radius = 0;
  for (int i = 0; i < 6; ++i) radius = std::max(radius, std::abs(eig.eigenvalues()[i]));
  EXPECT_NEAR(r["spectral_radius"].get<double>(), radius, 1e-6);
  EXPECT_LT(radius, 1.0);
  ASSERT_EQ(r["eigenvalues"].size(), 6u);
  double largest = 0;
  for (const json& e : r["eigenvalues"]) largest = std::max(largest, std::hypot(e[0].get<double>(), e[1].get<double>()));
  EXPECT_NEAR(largest, radius, 1e-6);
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
